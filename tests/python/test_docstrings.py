"""Every public function and method has a docstring, and the numeric ones state their units."""

import inspect

import flemc

UNIT_MARKERS = ("[s]", "[m]", "[rad", "[m/s", "[N", "[kg", "[Hz]", "SI units")


def public_callables():
    for name in flemc.__all__:
        value = getattr(flemc, name)
        if callable(value):
            yield name, value
        if inspect.isclass(value):
            for attr, member in vars(value).items():
                if not attr.startswith("_"):
                    yield f"{name}.{attr}", member


def test_every_function_has_a_docstring():
    missing = [name for name, value in public_callables() if not (inspect.getdoc(value) or "")]
    assert missing == []


def test_every_function_starts_with_its_signature():
    for name, value in public_callables():
        if inspect.isclass(value) or isinstance(value, property):
            continue
        short = name.rsplit(".", 1)[-1]
        first = (inspect.getdoc(value) or "").splitlines()[0]
        assert first.startswith(short + "("), (name, first)
    assert inspect.getdoc(flemc.min_snap).startswith(
        "min_snap(waypoints, durations, order=4, start=None, end=None) -> ndarray")


def test_the_commands_state_their_units():
    for function in (flemc.min_snap, flemc.plan, flemc.simulate, flemc.tune, flemc.identify,
                     flemc.read_log, flemc.FlatMap.evaluate, flemc.Trajectory.sample):
        doc = inspect.getdoc(function)
        assert any(marker in doc for marker in UNIT_MARKERS), function.__name__


def test_help_of_plan_says_the_units():
    doc = inspect.getdoc(flemc.plan)
    assert "[m" in doc and "[s]" in doc
    assert "units" in inspect.getdoc(flemc).lower()
