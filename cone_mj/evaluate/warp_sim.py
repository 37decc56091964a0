"""BatchSim's interface over MuJoCo Warp: nworld copies of the same compiled model on one Warp device.

The world code (placement, observation, commands, contacts) runs on the host
on float64 mirrors of qpos, qvel, ctrl and sensordata, exactly as it does on
mujoco.batch; one copy goes each way per iteration (ctrl up before the
substeps, qpos/qvel/sensordata down after the sensing pass). The physics and
the sensing pass run on the device in float32. Imports Warp: only eval=warp
loads this module.
"""

from __future__ import annotations

import dataclasses
import time

import mujoco
import numpy as np

from cone_mj.evaluate.warp_import import import_warp
from cone_mj.world.builder import SENSORS_OFF

wp, mjw = import_warp()

# Overflows that make a world's physics wrong (not the solver's iteration limit, which C MuJoCo also hits).
FATAL_OVERFLOW = (
    mjw.OverflowType.NEFC
    | mjw.OverflowType.NJMAX_NNZ
    | mjw.OverflowType.BROADPHASE
    | mjw.OverflowType.NARROWPHASE
    | mjw.OverflowType.CCD
)
_COLLISION_SENSORS = (
    mujoco.mjtSensor.mjSENS_GEOMDIST,
    mujoco.mjtSensor.mjSENS_GEOMNORMAL,
    mujoco.mjtSensor.mjSENS_GEOMFROMTO,
)
_NEIGHBOURS = 6  # robots one robot can touch at once (hexagonal packing of equal disks)


def contact_budget(model: mujoco.MjModel, n_robots: int) -> tuple[int, int]:
    """Contacts and constraint rows one world can need at most: (nconmax, njmax).

    Every robot geom that collides with the floor (wheels, casters) touches
    it once; every shell touches at most 6 others and 2 walls (a corner); a
    contact takes condim rows (elliptic cones). Sized from the model, not from
    Warp's default guess (64 rows), which team type 10 on wheels fills at rest
    (16 wheels x 3 + 16 casters) before any shell contact.
    """
    floor = np.flatnonzero((model.geom_bodyid == 0) & (model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE))
    robot = model.geom_bodyid != 0
    on_floor = np.zeros(model.ngeom, dtype=bool)
    for f in floor:
        on_floor |= robot & (
            ((model.geom_contype & model.geom_conaffinity[f]) != 0)
            | ((model.geom_conaffinity & model.geom_contype[f]) != 0)
        )
    shell_rows = 3  # shells: condim 3
    shell_contacts = n_robots * _NEIGHBOURS // 2 + 2 * n_robots
    # Warp's distance sensors read contacts of the collision pass: up to 2 per sensed pair (capsule-capsule)
    sensor_contacts = 2 * int(np.isin(model.sensor_type, _COLLISION_SENSORS).sum())
    nconmax = int(on_floor.sum()) + shell_contacts + sensor_contacts
    njmax = int(model.geom_condim[on_floor].sum()) + shell_rows * shell_contacts
    return nconmax, njmax


def data_bytes(model: mujoco.MjModel, nworld: int, n_robots: int, device=None) -> int:
    """Device memory (bytes) of a Data of nworld worlds, extrapolated from a Data of 1 and one of 2 worlds."""
    with wp.ScopedDevice(device):
        small = [_allocated(mjw.make_data(model, nworld=n, **_sizes(model, n_robots))) for n in (1, 2)]
    return int(small[0] + (small[1] - small[0]) * (nworld - 1))


def _allocated(obj) -> int:
    total = 0
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name, None)
        if isinstance(value, wp.array):
            total += value.capacity
        elif dataclasses.is_dataclass(value):
            total += _allocated(value)
    return total


def _sizes(model: mujoco.MjModel, n_robots: int) -> dict:
    nconmax, njmax = contact_budget(model, n_robots)
    return {"nconmax": nconmax, "njmax": njmax}


class WarpSim:
    """nworld simulations of one model on a Warp device, with BatchSim's interface.

    Unlike BatchSim every world steps every iteration (Warp steps whole
    batches); the evaluator's scorer and counters ignore worlds whose epoch
    has ended, so results do not depend on it.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        nworld: int,
        *,
        n_robots: int,
        device: str = "cpu",
        deterministic: bool = True,
        graphs: bool | None = None,
    ):
        self.model, self.nsim, self.device = model, int(nworld), wp.get_device(device)
        self._graphs = self.device.is_cuda if graphs is None else bool(graphs)
        with wp.ScopedDevice(self.device):
            self._m = mjw.put_model(model)
            self._m.opt.warn_overflow = 0  # no kernel prints: check_overflow reads the flags after a rollout
            # C MuJoCo's solver tolerance, not Warp's float32 floor of 1e-6: at 1e-6 a robot turning tightly
            # on wheels drifts 2.6e-6 m an iteration from C MuJoCo; at 1e-8 Newton takes the same 1-4
            # iterations
            self._m.opt.tolerance.fill_(float(model.opt.tolerance))
            # stable contact order, canonical constraint rows, invariant atomics: the same seed gives the same
            # run
            self._m.opt.deterministic = int(
                mjw.DeterminismType.ALL if deterministic else mjw.DeterminismType.NONE
            )
            self._d = mjw.make_data(model, nworld=self.nsim, **_sizes(model, n_robots))
        self._step_flags = int(self._m.opt.disableflags)
        self._sense_flags = self._step_flags & ~SENSORS_OFF
        self.qpos = np.zeros((self.nsim, model.nq))
        self.qvel = np.zeros((self.nsim, model.nv))
        self.ctrl = np.zeros((self.nsim, model.nu))
        self.sensordata = np.zeros((self.nsim, model.nsensordata))
        self._host_state = (
            True  # qpos/qvel were written on the host (placement): upload before the next launch
        )
        self._captured: dict = {}
        # wall and process CPU time in device passes (launches to their end) and host copies, for benchmarks
        self.seconds = {"device": 0.0, "copies": 0.0, "device_cpu": 0.0, "copies_cpu": 0.0}

    # -- transfers ---------------------------------------------------------
    def _upload_state(self) -> None:
        if self._host_state:
            self._d.qpos.assign(self.qpos.astype(np.float32))
            self._d.qvel.assign(self.qvel.astype(np.float32))
            self._host_state = False

    def _clock(self, key: str, wall: float, cpu: float) -> None:
        self.seconds[key] += time.perf_counter() - wall
        self.seconds[key + "_cpu"] += time.process_time() - cpu

    def _download(self) -> None:
        wall, cpu = time.perf_counter(), time.process_time()
        wp.synchronize_device(self.device)
        self._clock("device", wall, cpu)
        wall, cpu = time.perf_counter(), time.process_time()
        np.copyto(self.qpos, self._d.qpos.numpy())
        np.copyto(self.qvel, self._d.qvel.numpy())
        np.copyto(self.sensordata, self._d.sensordata.numpy())
        self._clock("copies", wall, cpu)

    def check_overflow(self, flags: np.ndarray | None = None) -> None:
        """RuntimeError when any world ran out of contacts or constraint rows (its physics would be wrong).

        flags: the overflow flags already downloaded (the device loop's results row), else read from the
        device.
        """
        bad = (self._d.overflow.numpy() if flags is None else flags) & int(FATAL_OVERFLOW)
        if bad.any():
            worlds = np.flatnonzero(bad)
            names = mjw.OverflowType(int(np.bitwise_or.reduce(bad[worlds]))).name
            raise RuntimeError(
                f"MuJoCo Warp overflow ({names}) in {len(worlds)} of {self.nsim} worlds: "
                "raise WarpSim's contact budget (warp_sim.contact_budget)"
            )

    def solver_limit_worlds(self) -> int:
        """Worlds whose solver hit its iteration limit since their reset (allowed, as in C MuJoCo; for
        benchmarks)."""
        return int(((self._d.overflow.numpy() & int(mjw.OverflowType.ITERATIONS)) != 0).sum())

    # -- BatchSim's interface ------------------------------------------------
    def reset(self, ids: np.ndarray | None = None) -> None:
        """Worlds ids (None: every one) back to the model defaults (state only, no forward), mirrored on the
        host."""
        self._upload_state()
        with wp.ScopedDevice(self.device):
            mask = None
            if ids is not None:
                flags = np.zeros(self.nsim, dtype=np.int32)
                flags[np.asarray(ids, dtype=int)] = 1
                mask = wp.array(flags, dtype=wp.int32)
            mjw.reset_data(self._m, self._d, mask)
        self._download()
        self.ctrl[slice(None) if ids is None else ids] = 0.0
        self._host_state = True

    def forward(self) -> None:
        self._upload_state()
        with wp.ScopedDevice(self.device):
            mjw.forward(self._m, self._d)
        self._download()

    def step(self, nstep: int, ids: np.ndarray | None = None) -> None:
        """nstep physics steps of every world (ids is accepted for BatchSim's interface; all worlds step)."""
        self._upload_state()
        wall, cpu = time.perf_counter(), time.process_time()
        self._d.ctrl.assign(self.ctrl.astype(np.float32))  # into the same device memory: graphs stay valid
        self._clock("copies", wall, cpu)
        self._run(("step", int(nstep)), lambda: [mjw.step(self._m, self._d) for _ in range(nstep)])

    def sense(self, ids: np.ndarray | None = None) -> None:
        """The sensing pass at the current state (kinematics, then the position-stage sensors), then one copy
        down."""
        self._upload_state()
        self._run(("sense",), self._sense)
        self._download()

    def _sense(self) -> None:
        """Kinematics, the collision pass, the position-stage sensors (no inertia, constraints or
        transmission).

        Unlike C MuJoCo, whose distance sensors call mj_geomDistance, Warp's
        read the collision pass's sensor contacts, so it runs here with
        contacts on (the C pass runs without them: SENSE_FLAGS).
        """
        opt = self._m.opt
        opt.disableflags = self._sense_flags
        try:
            mjw.fwd_kinematics(self._m, self._d)
            mjw.collision(self._m, self._d)
            self._d.sensordata.zero_()
            mjw.sensor_pos(self._m, self._d)
        finally:
            opt.disableflags = self._step_flags

    def device_step(self, nstep: int) -> None:
        """nstep substeps from the device's own ctrl: launches only, no copy (the device loop's iteration)."""
        for _ in range(nstep):
            mjw.step(self._m, self._d)

    def device_sense(self) -> None:
        """The sensing pass at the device's state: launches only, no copy."""
        self._sense()

    def _run(self, key, fn) -> None:
        """Launch fn's kernels; on CUDA (graphs) capture them once and replay the graph."""
        wall, cpu = time.perf_counter(), time.process_time()
        with wp.ScopedDevice(self.device):
            if not self._graphs:
                fn()
            else:
                graph = self._captured.get(key)
                if graph is None:
                    with wp.ScopedCapture() as capture:
                        fn()
                    graph = self._captured[key] = capture.graph
                wp.capture_launch(graph)
        self._clock("device", wall, cpu)

    def data(self, sim: int) -> mujoco.MjData:
        """One world's host state as a C MjData (forward-evaluated, for rendering)."""
        d = mujoco.MjData(self.model)
        d.qpos[:], d.qvel[:], d.ctrl[:] = self.qpos[sim], self.qvel[sim], self.ctrl[sim]
        mujoco.mj_forward(self.model, d)
        return d
