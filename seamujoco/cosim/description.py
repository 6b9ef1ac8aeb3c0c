"""The descriptions an FMU carries and its host reads: FMI 2.0's and FMI 3.0's
modelDescription.xml, built from a slave instance's ports (units, descriptions, causality,
start values, dimensions), and OSP's OspModelDescription.xml with the variable groups."""

from __future__ import annotations

import uuid
from pathlib import Path
from xml.dom.minidom import parseString
from xml.etree.ElementTree import Element, SubElement, tostring

from seamujoco.cosim import ports
from seamujoco.io.files import replacing


def fmi2_model_description(slave, model: str) -> bytes:
    """FMI 2.0 modelDescription.xml of a slave instance: every port with its unit and
    description; outputs listed in Outputs and InitialUnknowns."""
    from pythonfmu import Fmi2Causality

    import seamujoco

    # FMI 2 has no field naming the execution tool: the description says it
    tool = (f"; needs its execution tool, a Python with seamujoco {seamujoco.__version__} "
            "(documentation/index.html)")
    root = Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": model, "guid": "{" + str(uuid.uuid4()) + "}",
        "description": type(slave).description + tool, "author": "seamujoco",
        "generationTool": "seamujoco fmu (pythonfmu runtime)",
        "variableNamingConvention": "structured", "numberOfEventIndicators": "0"})
    SubElement(root, "CoSimulation", {
        "modelIdentifier": model, "needsExecutionTool": "true",
        "canHandleVariableCommunicationStepSize": "true", "canInterpolateInputs": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canGetAndSetFMUstate": "false",
        "canSerializeFMUstate": "false", "canNotUseMemoryManagementFunctions": "true"})
    unit_definitions(root, slave.units.values())
    SubElement(root, "DefaultExperiment", {"startTime": "0", "stepSize": "0.01"})
    variables = SubElement(root, "ModelVariables")
    outputs = []
    for index, var in enumerate(slave.vars.values(), start=1):
        causality = var.causality.name
        attrib = {"name": var.name, "valueReference": str(var.value_reference),
                  "description": var.description or "", "causality": causality,
                  "variability": var.variability.name}
        if causality == "output":
            attrib["initial"] = "calculated"
            outputs.append(index)
        node = SubElement(variables, "ScalarVariable", attrib)
        kind = type(var).__name__
        typed = {}
        if causality == Fmi2Causality.input.name:
            start = var.getter()
            typed["start"] = (repr(float(start)) if kind == "Real" else
                              str(int(start)) if kind == "Integer" else str(start))
        if kind == "Real":
            typed["unit"] = slave.units[var.value_reference]
        SubElement(node, kind, typed)
    # every output's direct dependencies declared ("" none: a state output), so that a host
    # sees no algebraic loop where there is none
    indices = {var.name: i for i, var in enumerate(slave.vars.values(), start=1)}
    names = {i: name for name, i in indices.items()}
    depends = output_dependencies(slave)
    structure = SubElement(root, "ModelStructure")
    out_node = SubElement(structure, "Outputs")
    init_node = SubElement(structure, "InitialUnknowns")
    for index in outputs:
        inputs = [str(indices[n]) for n in depends.get(names[index], [])]
        attrib = {"index": str(index), "dependencies": " ".join(inputs)}
        if inputs:
            attrib["dependenciesKind"] = " ".join(["dependent"] * len(inputs))
        SubElement(out_node, "Unknown", attrib)
        SubElement(init_node, "Unknown", dict(attrib))
    return parseString(tostring(root, "UTF-8")).toprettyxml(encoding="UTF-8")


def unit_definitions(root: Element, names) -> None:
    """The UnitDefinitions of a model description (FMI 2 and 3 alike): each unit in
    ``names`` once, with its SI base units from ports.UNITS."""
    units = SubElement(root, "UnitDefinitions")
    for name in sorted(set(names)):
        unit = SubElement(units, "Unit", {"name": name})
        SubElement(unit, "BaseUnit", {k: str(v) for k, v in ports.UNITS[name].items()})


FLOW_FIELDS = ("current_x", "current_y", "current_z", "wind_x", "wind_y", "wind_z")
"""A query point's flow, in the order both sides' flow groups list it."""


def _groups(slave) -> dict[str, list[str]]:
    """OSP variable groups, each of one causality and listed in the same order on the
    environment and its consumers, so that a VariableGroupConnection pairs them member by
    member: the constants, ``wave_count``, the wave components (one group each, inside
    "waves"), each query point's position and flow apart (and the environment's elevation
    there), the vessel's motion, the crane load and the lift's channels, each jet's source
    (level 4) and the jet law (jet_count, jet_spreading)."""
    names = [v.name for v in slave.vars.values()]
    present = set(names)
    groups: dict[str, list[str]] = {}
    constants = [n for n, _u, _t in (*ports.CONSTANTS, *ports.SEA_SCALARS) if n in present]
    if constants:
        groups["constants"] = constants
    if "wave_count" in present:
        groups["wave_count"] = ["wave_count"]
    heads = list(dict.fromkeys(n.split(".")[0] for n in names if "." in n))
    for head in heads:
        if head.startswith("wave_"):
            groups[head] = [n for n in names if n.split(".")[0] == head]
        elif head.startswith("point_") or head in ("hull_current", "hull_wind", "payload_flow"):
            groups[f"{head}.position"] = [f"{head}.{a}" for a in ports.AXES]
            groups[f"{head}.flow"] = [f"{head}.{f}" for f in FLOW_FIELDS]
            if f"{head}.elevation" in present:
                groups[f"{head}.elevation"] = [f"{head}.elevation"]
        elif head in ("vessel", "crane_load", "crane_base", "payload", "crane_tip", "dp") \
                or head.startswith("jet_"):
            groups[head] = [n for n in names if n.split(".")[0] == head]
    law = [n for n in ("jet_count", ports.JET_SPREADING[0]) if n in present]
    if law:
        groups["jet_law"] = law
    return groups


def _is_wave(group: str) -> bool:
    """A wave component's group, wave_<k> (not wave_count)."""
    return group.startswith("wave_") and group[5:].isdigit()


def output_dependencies(slave) -> dict[str, list[str]]:
    """The inputs each output depends on directly within a communication point (FMI 2's
    ModelStructure dependencies): the environment's flow and elevation at a query point on
    that point's position, its flow also on every jet source (level 4); every other output
    on the model's state alone (computed at the end of a step), so none."""
    names = [v.name for v in slave.vars.values()]
    inputs = {v.name for v in slave.vars.values() if v.causality.name == "input"}
    jets = [n for n in names if n.startswith("jet_") and "." in n and n in inputs]
    out: dict[str, list[str]] = {}
    for name in names:
        head, _, field = name.partition(".")
        if head.startswith("point_") and field in (*FLOW_FIELDS, "elevation"):
            # the current there carries the jets (level 4) as they are set now
            out[name] = [f"{head}.{a}" for a in ports.AXES] + (jets if field in FLOW_FIELDS
                                                                else [])
    return out


def write_osp_model_description(slave, path: Path) -> None:
    """The OspModelDescription.xml of an FMI 2 slave: its variable groups (``_groups``)."""
    root = Element("OspModelDescription", {
        "xmlns": "https://open-simulation-platform.com/OspModelDescription/1.0.1",
        "version": "1.0"})
    node = SubElement(root, "VariableGroups")
    groups = _groups(slave)
    waves = [g for g in groups if _is_wave(g)]
    if waves:
        all_waves = SubElement(node, "Generic", {"name": "waves"})
        for g in waves:
            wave = SubElement(all_waves, "Generic", {"name": g})
            for v in groups[g]:
                SubElement(wave, "Variable", {"ref": v})
    for g, members in groups.items():
        if _is_wave(g):
            continue
        group = SubElement(node, "Generic", {"name": g})
        for v in members:
            SubElement(group, "Variable", {"ref": v})
    write_xml(path, root)


def write_xml(path: Path, root: Element) -> None:
    """``root`` as an indented UTF-8 XML file, written whole or not at all."""
    with replacing(Path(path)) as tmp:
        tmp.write_bytes(parseString(tostring(root, "UTF-8")).toprettyxml(encoding="UTF-8"))


def fmi3_model_description(slave, model: str) -> bytes:
    """FMI 3.0 modelDescription.xml of a slave instance: every port with its unit,
    description and dimensions; outputs listed as Output and InitialUnknown."""
    root = Element("fmiModelDescription", {
        "fmiVersion": "3.0", "modelName": model,
        "instantiationToken": "{" + str(uuid.uuid4()) + "}",
        "description": type(slave).description, "author": "seamujoco",
        "generationTool": "seamujoco fmu (pythonfmu3 runtime)",
        "variableNamingConvention": "structured"})
    SubElement(root, "CoSimulation", {
        "modelIdentifier": model, "needsExecutionTool": "true",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canGetAndSetFMUState": "false",
        "canSerializeFMUState": "false", "canHandleVariableCommunicationStepSize": "true",
        "providesIntermediateUpdate": "false", "hasEventMode": "false"})
    unit_definitions(root, [p.unit for p in slave.table if p.unit])
    SubElement(root, "DefaultExperiment", {"startTime": "0", "stepSize": "0.01"})
    variables = SubElement(root, "ModelVariables")
    for ref, port in enumerate(slave.table):
        attrib = {"name": port.name, "valueReference": str(ref),
                  "description": port.description, "causality": port.causality,
                  "variability": port.variability}
        if port.unit:
            attrib["unit"] = port.unit
        if port.causality == "output":
            attrib["initial"] = "calculated"
        if port.causality == "input":
            start = slave.get_float64([ref])
            attrib["start"] = " ".join(repr(float(v)) for v in start)
        node = SubElement(variables, port.kind, attrib)
        for extent in port.shape:
            SubElement(node, "Dimension", {"start": str(extent)})
    structure = SubElement(root, "ModelStructure")
    outputs = [str(ref) for ref, port in enumerate(slave.table) if port.causality == "output"]
    for kind in ("Output", "InitialUnknown"):
        for ref in outputs:
            SubElement(structure, kind, {"valueReference": ref})
    return parseString(tostring(root, "UTF-8")).toprettyxml(encoding="UTF-8")
