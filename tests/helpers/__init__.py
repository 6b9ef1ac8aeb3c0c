"""What several test modules share (on the tests' path: pyproject's pytest ``pythonpath``)."""
