import os

from hypothesis import settings

# No per-example deadline: a noisy 2-core CI machine must not turn a slow
# example into a failure. Under CI the examples are also derandomized, so a
# run can be repeated exactly; locally each run explores new inputs.
settings.register_profile("default", deadline=None)
settings.register_profile("ci", deadline=None, derandomize=True)
settings.load_profile("ci" if os.environ.get("CI") else "default")

# The oracle scripts run by hand in a venv of their own (evo is GPL-3 and no
# dependency): not test modules, so not imported for doctests.
collect_ignore = ["oracles/evo_figures.py"]
