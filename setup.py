"""Build configuration beyond pyproject.toml: ship models/ and scenarios/ inside the wheel.

The two folders stay at the top of the repository; the wheel carries them as package data of
`cell` under `cell/_data/models` and `cell/_data/scenarios`, where `cell.paths` finds them in an
installed copy (a checkout and an editable install read the top-level folders themselves).
"""

from setuptools import find_namespace_packages, setup

DATA_PACKAGES = {"cell._data.models": "models", "cell._data.scenarios": "scenarios"}

setup(
    packages=find_namespace_packages(include=["cell*", "controllers*"]) + list(DATA_PACKAGES),
    package_dir=DATA_PACKAGES,
    package_data={name: ["**/*"] for name in DATA_PACKAGES},
)
