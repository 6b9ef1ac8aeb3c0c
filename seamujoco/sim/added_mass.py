"""Added mass of a free body inside MuJoCo's mass matrix.

A force -A_inf x'' computed from the previous step's acceleration is unstable when A_inf is
of the order of the body's mass (a barge's heave added mass is about 2.5 times its mass).
Instead the infinite-frequency added mass joins the inertia of the free joint's six dofs in
MuJoCo's own mass matrix, every step, between ``mj_step1`` and ``mj_step2``:

    M_q  <-  M_q + J^T A_inf J,   J = diag(S^T, S^T R)

because the free joint's velocity q' = (v_O in world axes, omega in body axes), and the
velocity in the axes S in which A_inf is given (the seakeeping frame, or S = R for body axes)
is nu = (S^T v_O, S^T R omega) = J q', with R the body's rotation and O its frame origin
(where A_inf is referred). The matrix is then re-factorised (``mj_factorM``) so that the
smooth dynamics, the constraint solver and the implicit integrators all see M + A.

What this leaves out: the velocity-dependent part of the added mass (dJ/dt A q': Coriolis and
Munk moments, and the slow turning of S), quadratic in the velocities; linear seakeeping
(Cummins' equation) neglects them too. The constraint regularisation computed in
``mj_step1`` (efc_R, from the diagonal of the unmodified inverse inertia) is not updated.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from seamujoco.hydro._hull_kernel import add_added_mass, seakeeping_jacobian


class AddedMassInjector:
    """Adds a body-frame 6x6 added-mass matrix to a free body's block of ``data.M``."""

    def __init__(self, model: mujoco.MjModel, body_id: int, added_mass: np.ndarray) -> None:
        joint = int(model.body_jntadr[body_id])
        if joint < 0 or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError("added mass needs a body on a free joint")
        self.body_id = body_id
        self.dof = int(model.jnt_dofadr[joint])
        self.added_mass = np.array(added_mass, float)
        rows, cols, index = [], [], []
        for r in range(6):
            row = self.dof + r
            start, count = int(model.M_rowadr[row]), int(model.M_rownnz[row])
            colind = list(model.M_colind[start:start + count])
            for c in range(r + 1):
                if self.dof + c not in colind:
                    raise RuntimeError("mass matrix lacks the free joint's 6x6 block")
                rows.append(r)
                cols.append(c)
                index.append(start + colind.index(self.dof + c))
        self.rows = np.array(rows)
        self.cols = np.array(cols)
        self.index = np.array(index)

    def add(self, model: mujoco.MjModel, data: mujoco.MjData, heading: float) -> None:
        """After ``mj_step1``: add the added mass, given in the axes Rz(heading), to data.M;
        the caller re-factorises M once all additions are made."""
        j = np.zeros((6, 6))
        seakeeping_jacobian(math.cos(heading), math.sin(heading),
                            data.xmat[self.body_id].reshape(3, 3), j)
        add_added_mass(data.M, self.index, self.rows, self.cols, self.added_mass, j,
                       np.empty((6, 6)))

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData, heading: float) -> None:
        """``add`` and re-factorise M (the vessel simulation does this inside its compiled
        step)."""
        self.add(model, data, heading)
        mujoco.mj_factorM(model, data)
