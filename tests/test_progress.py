"""Progress bars: none off a terminal; on one, the slices reach the same end and stop
where a monitor stops the run."""

import io

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import Integrator, ConstantVectorSource

from drake_walk.builders.simulation import PROGRESS_SLICE, _advance_with_bar
from drake_walk.common.progress import progress_bar


class _Bar:
    """What the slicing loop needs of a tqdm bar."""

    def __init__(self):
        self.n = 0.0

    def update(self, amount):
        self.n += amount


def _integrator_simulator():
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource([1.0]))
    integrator = builder.AddSystem(Integrator(1))
    builder.Connect(source.get_output_port(), integrator.get_input_port())
    diagram = builder.Build()
    return Simulator(diagram), diagram, integrator


def test_no_bar_off_a_terminal(monkeypatch):
    monkeypatch.setattr("sys.stderr", io.StringIO())
    assert progress_bar(10.0, "walk", unit="s") is None


def test_the_slices_reach_the_end_as_one_advance_does():
    simulator, diagram, integrator = _integrator_simulator()
    simulator.Initialize()
    bar = _Bar()
    _advance_with_bar(simulator, 0.55, bar)
    context = simulator.get_context()
    assert context.get_time() == 0.55
    state = integrator.GetMyContextFromRoot(context).get_continuous_state_vector()
    assert abs(state[0] - 0.55) < 1e-12
    assert abs(bar.n - 0.55) < 1e-12


def test_the_slices_stop_where_the_monitor_ends_the_run():
    simulator, diagram, integrator = _integrator_simulator()
    simulator.set_monitor(lambda root: EventStatus.ReachedTermination(None, "fell")
                          if root.get_time() >= 0.25 else EventStatus.Succeeded())
    simulator.Initialize()
    bar = _Bar()
    _advance_with_bar(simulator, 2.0, bar)
    # It stops within the slice in which the monitor fired, not at the end.
    assert 0.25 <= simulator.get_context().get_time() <= 0.25 + PROGRESS_SLICE + 1e-9
    assert abs(bar.n - simulator.get_context().get_time()) < 1e-12
