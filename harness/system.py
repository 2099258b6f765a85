"""The mission as a system of FMUs: systems/mission.ssp (SSP 1.0, the FMI 2.0 FMUs) and its twin
systems/mission-fmi3.ssp (the same SystemStructure.ssd with the FMI 3.0 FMUs) hold the glider and the
BallastController, the mission controller: the glider's depth, heading, heading rate, position through
the water and position over ground wired to the controller, its ballast and rudder commands to the
glider. Four masters fly them: the harness's own (fly_engine: the flight engine, each component beside
the glider an FMUController wired as the SSD says), fmpy's SSP support (fly_fmpy, FMI 2.0 only), the
Ecos engine (fly_ecos, ecospy) and libcosim (fly_libcosim, libcosimpy, FMI 2.0 only). All return the same
columns, sampled at the end of every communication step, with the start as the first row. with_parameters writes a copy of a system with more parameter
bindings (a mission's waypoints), which every master then flies alike."""

import atexit
import contextlib
import functools
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np

from .errors import UsageError
from .fmu import REPO

MISSION_SSP = REPO / "systems" / "mission.ssp"
SYSTEMS = {2: MISSION_SSP, 3: REPO / "systems" / "mission-fmi3.ssp"}  # by FMI version, built by build.sh
SSD = "SystemStructure.ssd"
PARAMETER_SET = "mission"
FLOWN = "glider"  # the component the engine flies; the others are coupled to it
CONTROLLER = "controller"
COLUMNS = {"x": "glider.x", "z": "glider.z", "theta": "glider.theta", "tank_mass": "glider.tank_mass",
           "north": "glider.north", "east": "glider.east", "heading": "glider.heading",
           "ballast_command": "controller.ballast_command", "rudder_command": "controller.rudder_command",
           "mode": "controller.mode", "waypoint_index": "controller.waypoint_index",
           "dr_north": "controller.dr_north", "dr_east": "controller.dr_east"}
NAMESPACES = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
              "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
              "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
              "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}


def _table(times, values):
    dtype = [("time", float)] + [(name, float) for name in COLUMNS]
    return np.array([(t, *row) for t, row in zip(times, values)], dtype=dtype)


def _parameters(element):
    """{name: value} of a component's parameter bindings in the SSD."""
    return {p.name: float(p.value) for binding in element.parameterBindings
            for parameter_set in binding.parameterValues for p in parameter_set.parameters}


def _read(ssp):
    from fmpy.ssp.ssd import read_ssd
    ssp = Path(ssp)
    if not ssp.exists():
        raise UsageError(f"{ssp} does not exist: run ./build.sh first")
    return read_ssd(str(ssp))


def parameters(ssp=MISSION_SSP):
    """{component: {name: value}} of the SSD's parameter bindings."""
    return {e.name: _parameters(e) for e in _read(ssp).system.elements}


def default_experiment(ssp=MISSION_SSP):
    """(start, stop, step) of the SSD's DefaultExperiment: stopTime and the OSP annotation's baseStepSize."""
    root = ET.fromstring(zipfile.ZipFile(ssp).read(SSD))
    experiment = root.find("ssd:DefaultExperiment", NAMESPACES)
    step = experiment.find(".//osp:FixedStepAlgorithm", NAMESPACES)
    return float(experiment.get("startTime", 0)), float(experiment.get("stopTime")), float(step.get("baseStepSize"))


def ssd_parameter_set(ssp=MISSION_SSP):
    """The component parameter bindings of the SSD as one fmpy ParameterSet with full names
    (fmpy's simulate_ssp applies only a parameter set it is given)."""
    from fmpy.ssp.ssd import Parameter, ParameterSet
    merged = ParameterSet(name=PARAMETER_SET)
    for element in _read(ssp).system.elements:
        for binding in element.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    merged.parameters.append(Parameter(name=f"{element.name}.{p.name}", type=p.type, value=p.value))
    return merged


def with_parameters(ssp, bindings, target):
    """Write `target`, a copy of the system `ssp` whose parameter set `mission` binds {component: {name:
    value}} too (a value given replaces the SSD's; its connector is declared if the SSD had none)."""
    for prefix, uri in NAMESPACES.items():
        ET.register_namespace(prefix, uri)
    with zipfile.ZipFile(ssp) as source:
        root = ET.fromstring(source.read(SSD))
        components = {c.get("name"): c for c in root.iter(f"{{{NAMESPACES['ssd']}}}Component")}
        for name, values in bindings.items():
            if name not in components:
                raise UsageError(f"{Path(ssp).name} has no component {name!r}")
            _bind(components[name], values)
        with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as copy:
            for entry in source.infolist():
                data = source.read(entry)
                if entry.filename == SSD:
                    data = b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8")
                copy.writestr(entry, data)
    return Path(target)


def _bind(component, values):
    ssd, ssc, ssv = (f"{{{NAMESPACES[p]}}}" for p in ("ssd", "ssc", "ssv"))
    connectors = component.find(f"{ssd}Connectors")
    declared = {c.get("name") for c in connectors}
    parameter_set = component.find(f"{ssd}ParameterBindings/{ssd}ParameterBinding/{ssd}ParameterValues/"
                                   f"{ssv}ParameterSet[@name='{PARAMETER_SET}']/{ssv}Parameters")
    if parameter_set is None:
        bindings = component.find(f"{ssd}ParameterBindings")
        if bindings is None:
            bindings = ET.SubElement(component, f"{ssd}ParameterBindings")
        values_element = ET.SubElement(ET.SubElement(bindings, f"{ssd}ParameterBinding"), f"{ssd}ParameterValues")
        parameter_set = ET.SubElement(ET.SubElement(values_element, f"{ssv}ParameterSet", version="1.0",
                                                    name=PARAMETER_SET), f"{ssv}Parameters")
    existing = {p.get("name"): p for p in parameter_set}
    for name, value in values.items():
        if name not in declared:
            ET.SubElement(ET.SubElement(connectors, f"{ssd}Connector", name=name, kind="parameter"), f"{ssc}Real")
        parameter = existing.get(name)
        if parameter is None:
            parameter = ET.SubElement(parameter_set, f"{ssv}Parameter", name=name)
            ET.SubElement(parameter, f"{ssv}Real")
        parameter.find(f"{ssv}Real").set("value", repr(float(value)))


@functools.lru_cache(maxsize=8)
def _unpacked(ssp, mtime):
    folder = tempfile.mkdtemp(prefix="ssp-")
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    with zipfile.ZipFile(ssp) as z:
        z.extractall(folder)
    return Path(folder)


def _recording_controller():
    from .engine import FMUController

    class Recorded(FMUController):
        """An FMUController that also reads the outputs `record` at every communication point (the
        engine's table holds only the flown FMU's variables)."""

        def __init__(self, *args, record=(), **kwargs):
            super().__init__(*args, **kwargs)
            self.record = tuple(record)
            self.fmu.real(self.record, "output")
            self.recorded = {}

        def start(self, start_time, stop_time, outputs):
            super().start(start_time, stop_time, outputs)
            self._kept = np.zeros(len(self.record))
            self._keep = self.instance._getter(self.fmu.real(self.record), self._kept)
            self.recorded = {}

        def values(self, t, outputs):
            fed = super().values(t, outputs)
            if self.record:
                self._keep()
                self.recorded[t] = self._kept.copy()
            return fed

    return Recorded


def fly_system(stop_time, step=1.0, ssp=MISSION_SSP, sources=(), record=None, parameters=None, stop_when=None,
               **options):
    """The system through the harness's flight engine: the glider co-simulated with every other component
    (an FMUController), each connection of the SSD a wire, each component's parameters its bindings (or
    `parameters`: {component: {name: value}} instead), every connector starting from what its FMU computes
    in initialization mode. `sources`: more input sources for the glider's inputs the SSD leaves open (the
    currents); `record`: {component: [outputs]} to read beside the glider's; stop_when(t, outputs) sees the
    glider's outputs and the recorded ones as "component.name". options go to CoSimulation.fly (progress,
    max_steps, on_warning). Returns the glider's rows (the engine's table) and {component: rows of
    `record`} on the same times."""
    from .engine import CoSimulation
    ssp = Path(ssp)
    ssd = _read(ssp)
    folder = _unpacked(str(ssp), ssp.stat().st_mtime_ns)
    elements = {e.name: e for e in ssd.system.elements}
    others = {}
    for c in ssd.system.connections:
        if FLOWN not in (c.startElement, c.endElement):
            raise UsageError(f"{ssp.name}: the connection {c.startElement}.{c.startConnector} -> {c.endElement}."
                             f"{c.endConnector} does not involve {FLOWN}: the engine couples each component to it")
        if c.endElement == FLOWN:  # an output of another component feeds an input of the glider
            others.setdefault(c.startElement, ({}, {}))[0][c.endConnector] = c.startConnector
        else:                      # an output of the glider is read by another component
            others.setdefault(c.endElement, ({}, {}))[1][c.endConnector] = c.startConnector
    record = record or {}
    bound = {name: _parameters(e) for name, e in elements.items()}
    bound.update(parameters or {})
    Recorded = _recording_controller()
    coupled = [Recorded(folder / elements[name].source, feeds, reads, bound.get(name), name,
                        record=record.get(name, ())) for name, (feeds, reads) in others.items()]
    until = None
    if stop_when is not None:
        def until(t, outputs):
            seen = dict(outputs)
            for source in coupled:
                seen.update((f"{source.name}.{n}", float(v)) for n, v in zip(source.record, source._kept))
            return stop_when(t, seen)
    with CoSimulation(folder / elements[FLOWN].source, FLOWN, "the system stopped") as glider:
        rows = glider.fly([*coupled, *sources], stop_time, step, start_values=bound.get(FLOWN), stop_when=until,
                          **options)
    recorded = {}
    for source in coupled:
        if source.record:  # at each recorded time, what the controller said last (a corner may sit 1e-9 s off)
            times = np.array(list(source.recorded))
            kept = np.array(list(source.recorded.values()))
            at = np.searchsorted(times, rows["time"] + 1e-9 * step, side="right") - 1
            recorded[source.name] = np.rec.fromarrays(kept[at].T, names=list(source.record))
    return rows, recorded


def fly_engine(stop_time, step=1.0, ssp=MISSION_SSP):
    """COLUMNS of the system flown by the harness's flight engine (fly_system)."""
    fed = {}
    for c in _read(ssp).system.connections:
        if c.endElement == FLOWN:
            fed[f"{c.startElement}.{c.startConnector}"] = c.endConnector
    record = {}
    for column in COLUMNS.values():
        component, name = column.split(".", 1)
        if component != FLOWN and column not in fed:
            record.setdefault(component, []).append(name)
    rows, recorded = fly_system(stop_time, step, ssp, record=record)
    columns = []
    for column in COLUMNS.values():
        component, name = column.split(".", 1)
        columns.append(rows[name] if component == FLOWN else rows[fed[column]] if column in fed
                       else recorded[component][name])
    return _table(rows["time"], np.column_stack(columns))


def fly_fmpy(stop_time, step=1.0, ssp=MISSION_SSP):
    """COLUMNS of the system flown by fmpy's simulate_ssp (FMI 2.0 systems only). fmpy labels each row with
    the start of the step it has just taken and gives no initial row: the first row is the engine's
    (what the FMUs compute in initialization mode)."""
    from fmpy.ssp.simulation import simulate_ssp
    rows = simulate_ssp(str(ssp), stop_time=stop_time, step_size=step, parameter_set=ssd_parameter_set(ssp))
    initial = fly_engine(step, step, ssp)[0]
    times = np.concatenate([[0.0], rows["time"] + step])
    values = [[initial[name] for name in COLUMNS]] + [[row[c] for c in COLUMNS.values()] for row in rows]
    return _table(times, values)


def fly_libcosim(stop_time, step=1.0, ssp=MISSION_SSP):
    """COLUMNS of the system flown by libcosim (the Open Simulation Platform's master, through libcosimpy;
    FMI 2.0 systems only: it refuses FMI 3.0 FMUs). libcosim reads its step from the SSD's OSP annotation and
    crashes (SIGSEGV) on an SSD without one, so such a system is refused here; its observer holds no value
    before the first step, so the first row is the engine's (what the FMUs compute in initialization mode)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    ssp = Path(ssp)
    try:
        default_experiment(ssp)
    except (AttributeError, TypeError, ValueError):
        raise UsageError(f"{ssp.name}: its DefaultExperiment names no step (osp:FixedStepAlgorithm baseStepSize), "
                         f"without which libcosim crashes") from None
    log_output_level(CosimLogLevel.ERROR)
    try:
        execution = CosimExecution.from_ssp_file(str(ssp), step_size=int(round(step * 1e9)))  # in nanoseconds
    except AssertionError:  # libcosimpy's way of saying that libcosim refused it
        from libcosimpy._internal import get_last_error_message
        raise UsageError(f"libcosim cannot run {ssp.name}: {get_last_error_message()}") from None
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    slaves = {info.name.decode(): info.index for info in execution.slave_infos()}
    references = {}
    for name, index in slaves.items():
        for variable in execution.slave_variables(index):
            references[f"{name}.{variable.name.decode()}"] = (index, variable.reference)
    read = [references[column] for column in COLUMNS.values()]
    initial = fly_engine(step, step, ssp)[0]
    values = [[initial[name] for name in COLUMNS]]
    steps = int(round(stop_time / step))
    for _ in range(steps):
        execution.step()
        values.append([observer.last_real_values(index, [reference])[0] for index, reference in read])
    return _table(step * np.arange(steps + 1), values)


@contextlib.contextmanager
def _temporary_folder():
    """TMPDIR a folder of its own while the block runs, removed after it: Ecos unpacks a system into the
    temporary folder and leaves it there (an ecos_ssp_* folder in /tmp for every flight)."""
    before = os.environ.get("TMPDIR")
    with tempfile.TemporaryDirectory(prefix="ecos-") as folder:
        os.environ["TMPDIR"] = folder
        try:
            yield
        finally:
            if before is None:
                del os.environ["TMPDIR"]
            else:
                os.environ["TMPDIR"] = before


def fly_ecos(stop_time, step=1.0, ssp=MISSION_SSP):
    """COLUMNS of the system flown by Ecos (ecospy). ecospy 0.7.2 reports no FMU's refusal (init returns True and
    no error with a controller that refused its parameters, and the flight goes on with that FMU's last outputs):
    the system's first step is flown by the engine first, so that a refused system is refused here too, with the
    FMU's reason (a refusal later in the flight Ecos does not show)."""
    from ecospy import EcosSimulation
    fly_engine(step, step, ssp)
    names = [column.replace(".", "::") for column in COLUMNS.values()]
    times, values = [], []
    with _temporary_folder(), EcosSimulation(ssp_path=str(ssp), step_size=step) as sim:
        sim.init(parameter_set=PARAMETER_SET)
        for _ in range(int(round(stop_time / step)) + 1):
            times.append(sim.get_time())
            values.append([sim.get_real(name) for name in names])
            if len(times) > stop_time / step:
                break
            sim.step()
        sim.terminate()
    return _table(times, values)
