"""<ModelStructure> declares the true dependencies, generated from the variable list and the rule set
of fmu_src/generate_variables.py: each input and each state is perturbed at a communication point
and exactly the declared outputs (and derivatives) move."""

import shutil
import subprocess
import sys
from ctypes import POINTER, c_double

import numpy as np

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave

from conftest import REPO
from harness.engine import fmi2_callbacks as _callbacks

sys.path.insert(0, str(REPO / "fmu_src"))
import generate_variables  # noqa: E402

GLIDER_MD = REPO / "modelDescription.xml"
CONTROLLER_MD = REPO / "fmu_src" / "controller" / "modelDescription.xml"
BUILD = REPO / "build"


@pytest.mark.parametrize("path", [GLIDER_MD, CONTROLLER_MD], ids=["glider", "controller"])
def test_model_structure_is_the_generated_one(path):
    assert path.read_text() == generate_variables.with_model_structure(path), (
        f"{path.name}'s <ModelStructure> is not the generated one: run "
        f"python3 fmu_src/generate_variables.py --write-model-structure {path.relative_to(REPO)}")


NEW_VARIABLE = ('    <ScalarVariable name="new_sensor" valueReference="{vr}" causality="{causality}" '
                'variability="continuous"{initial} description="a new variable"><Real unit="m"{start}/></ScalarVariable>\n')


@pytest.mark.parametrize("causality", ["output", "input"])
def test_a_new_variable_without_declared_dependencies_stops_the_generator(tmp_path, causality):
    text = GLIDER_MD.read_text()
    n = len(read_model_description(str(GLIDER_MD)).modelVariables)
    extra = NEW_VARIABLE.format(vr=n, causality=causality,
                                initial=' initial="calculated"' if causality == "output" else "",
                                start="" if causality == "output" else ' start="0"')
    path = tmp_path / "modelDescription.xml"
    path.write_text(text.replace("  </ModelVariables>", extra + "  </ModelVariables>"))
    with pytest.raises(SystemExit, match="new_sensor"):
        generate_variables.model_structure(path)


def declared(path):
    """{unknown name: set of known names} of Outputs and Derivatives, and of InitialUnknowns."""
    md = read_model_description(str(path))
    return ({u.variable.name: {d.name for d in u.dependencies} for u in md.outputs + md.derivatives},
            {u.variable.name: ({d.name for d in u.dependencies} if u.dependencies is not None else None)
             for u in md.initialUnknowns}, md)


def moved(before, after, names):
    return {n for n, a, b in zip(names, before, after) if a != b}


# A glider whose every dependency is alive: a rudder with a roll moment, a battery that moves the CM and, off the long axis, rolls
# it; a start frame off north, so that both currents move both horizontal rates; and (model exchange)
# the CB 15 m deep at the sea surface, so that buoyancy follows the depth (the default surface is out
# of reach).
ALIVE = {"battery_mass": 2.0, "battery_x": 0.1, "battery_z": 0.04, "heading0": 0.7, "K_MR_delta": 2.0, "surface_z": 15.0}

INPUT_STEPS = {"ballast_mass": 2.21, "battery_position": 0.01, "density_offset": 0.5, "rudder_angle": 0.05,
               "battery_roll": 0.3, "current_north": 0.1, "current_east": 0.1, "current_down": 0.05}
RULES = generate_variables.DEPENDENCIES["Glider"]


def instance(md, fmu, kind, messages):
    unzipped = extract(str(fmu))
    cls = FMU2Slave if kind == "cs" else FMU2Model
    inst = cls(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
               instanceName="deps")
    inst.instantiate(loggingOn=False, callbacks=_callbacks(messages))
    inst.setupExperiment(startTime=0.0)
    return inst, unzipped


def test_glider_outputs_follow_the_input_exactly_as_declared(fmu):
    """In co-simulation, with each input's rate set with its value: the outputs, and the state
    derivatives (local variables here), that the rules say follow it, and only those. The momenta's
    derivatives follow a current through its rate (the water frame's acceleration)."""
    deps, _, md = declared(GLIDER_MD)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    outputs += [u.variable.name for u in md.derivatives if u.variable.name not in outputs]
    messages = []
    slave, folder = instance(md, fmu, "cs", messages)
    try:
        # deep under the default surface, turning, the battery rolled off the plane
        cs_alive = dict({k: v for k, v in ALIVE.items() if k != "surface_z"}, rudder_angle=0.1, battery_roll=0.2)
        slave.setReal([vr[n] for n in cs_alive], list(cs_alive.values()))
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        for i in range(60):  # to a steady glide, the tank at rest near its command (the pump not saturated)
            slave.doStep(currentCommunicationPoint=float(i), communicationStepSize=1.0)
        for name, value in INPUT_STEPS.items():
            before = slave.getReal([vr[n] for n in outputs])
            slave.setReal([vr[name]], [value])
            slave.setRealInputDerivatives([vr[name]], [1], [0.001])
            after = slave.getReal([vr[n] for n in outputs])
            expected = {n for n in outputs if name in deps[n]}
            assert moved(before, after, outputs) == expected, name
            assert not expected & set(RULES["states"]), name
        assert {"U", "W", "Q", "speed", "alpha", "tank_mass_rate"} <= {n for n in outputs if "ballast_mass" in deps[n]}
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(folder, ignore_errors=True)
    assert not messages


def test_glider_outputs_and_derivatives_follow_each_state_and_the_input_exactly_as_declared(fmu):
    deps, _, md = declared(GLIDER_MD)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    states = [u.variable.derivative.name for u in md.derivatives]
    derivatives = [u.variable.name for u in md.derivatives]
    messages = []
    model, folder = instance(md, fmu, "me", messages)
    try:
        model.setReal([vr[n] for n in ALIVE], list(ALIVE.values()))
        model.enterInitializationMode()
        model.exitInitializationMode()
        model.newDiscreteStates()
        model.enterContinuousTimeMode()
        n = len(md.derivatives)
        x0 = np.zeros(n)
        model.getContinuousStates(x0.ctypes.data_as(POINTER(c_double)), n)

        def observe():
            dx = np.zeros(n)
            model.getDerivatives(dx.ctypes.data_as(POINTER(c_double)), n)
            return list(model.getReal([vr[name] for name in outputs])) + list(dx)

        def set_states(x):
            x = np.ascontiguousarray(x, dtype=float)
            model.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), n)

        # away from the origin and from Q = 0, where x, z and dT/dh_Q = Q multiply zero, and out of the
        # vertical plane, where the lateral terms multiply zero
        x0[states.index("x")], x0[states.index("z")], x0[states.index("y")] = 120.0, 15.0, -40.0
        x0[states.index("angular_momentum_CB")] += 0.5
        x0[states.index("roll")], x0[states.index("yaw")], x0[states.index("battery_roll_angle")] = 0.1, 0.3, 0.05
        x0[states.index("momentum_V")] += 0.5
        x0[states.index("angular_momentum_CB_x")] += 0.05
        x0[states.index("angular_momentum_CB_z")] += 0.1
        set_states(x0)
        names = outputs + [f"d/dt {s}" for s in states]
        unknown_of = dict(zip(names, outputs + derivatives))
        base = observe()

        def follows(known, name):
            """Declared, and not only through a current's rate (which FMI 2.0 model exchange cannot set)."""
            unknown = unknown_of[name]
            return known in deps[unknown] and known not in RULES["through_rates"].get(unknown, ())

        for j, state in enumerate(states):
            x = x0.copy()
            x[j] += 1e-6 * max(1.0, abs(x[j]))
            set_states(x)
            expected = {n for n in names if follows(state, n)}
            assert moved(base, observe(), names) == expected, state
        for name, value in INPUT_STEPS.items():
            set_states(x0)
            start = model.getReal([vr[name]])[0]
            model.setReal([vr[name]], [value])
            expected = {n for n in names if follows(name, n)}
            assert moved(base, observe(), names) == expected, name
            model.setReal([vr[name]], [start])
        model.terminate()
    finally:
        model.freeInstance()
        shutil.rmtree(folder, ignore_errors=True)
    assert not messages


@pytest.mark.parametrize("which", ["glider", "controller"])
def test_initial_unknowns_move_only_with_their_declared_knowns(fmu, which):
    path, fmu_path = (GLIDER_MD, fmu) if which == "glider" else (CONTROLLER_MD, BUILD / "BallastController.fmu")
    _, initial, md = declared(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unknowns = list(initial)
    knowns = [v for v in md.modelVariables if v.causality in ("parameter", "input") and v.variability != "constant"]
    messages = []
    slave, folder = instance(md, fmu_path, "cs", messages)
    try:
        slave.enterInitializationMode()
        base = slave.getReal([vr[n] for n in unknowns])
        for known in knowns:
            start = float(known.start)
            nudged = start * 1.01 if start else 0.01
            if known.max is not None and nudged > float(known.max):  # within its range (a share of 1 at most)
                nudged = start * 0.99
            slave.setReal([known.valueReference], [nudged])
            changed = moved(base, slave.getReal([vr[n] for n in unknowns]), unknowns)
            slave.setReal([known.valueReference], [start])
            undeclared = {n for n in changed if initial[n] is not None and known.name not in initial[n]}
            assert not undeclared, (known.name, undeclared)
        slave.exitInitializationMode()
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(folder, ignore_errors=True)
    assert not messages


def test_controller_outputs_do_not_follow_its_input_within_a_step():
    deps, _, md = declared(CONTROLLER_MD)
    assert all(d == set() for d in deps.values())
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    messages = []
    slave, folder = instance(md, BUILD / "BallastController.fmu", "cs", messages)
    try:
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        slave.setReal([vr["depth"]], [10.0])
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0)
        before = slave.getReal([vr[n] for n in outputs])
        slave.setReal([vr["depth"]], [40.0])  # past the target depth: the next step inflects
        assert moved(before, slave.getReal([vr[n] for n in outputs]), outputs) == set()
        slave.doStep(currentCommunicationPoint=1.0, communicationStepSize=1.0)
        assert moved(before, slave.getReal([vr[n] for n in outputs]), outputs) == {"ballast_command", "diving", "mode"}
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(folder, ignore_errors=True)
    assert not messages


def test_the_glider_and_controller_system_has_no_declared_algebraic_loop():
    """glider z -> controller depth -> ballast_command -> glider ballast_mass: neither link is direct."""
    glider, _, _ = declared(GLIDER_MD)
    controller, _, _ = declared(CONTROLLER_MD)
    assert "ballast_mass" not in glider["z"]
    assert "depth" not in controller["ballast_command"]


def test_fmpy_validates_both_fmus_with_their_dependencies(fmu):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(fmu)) == []
    assert validate_fmu(str(BUILD / "BallastController.fmu")) == []
    subprocess.run([sys.executable, str(REPO / "fmu_src/generate_variables.py"), "--model-structure", str(GLIDER_MD)],
                   check=True, capture_output=True)
