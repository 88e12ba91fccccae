"""The distribution that the README's quick start (`pip install .`) and the Docker image install: the tests run
on an editable install, so these check that a wheel would carry every package and every data file."""
import fnmatch
import tomllib

from tests.conftest import ROOT

SETUPTOOLS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def _package_dirs():
    listed = set(SETUPTOOLS["packages"])
    tops = {name.split(".")[0] for name in listed}
    found = {".".join(init.parent.relative_to(ROOT).parts)
             for top in tops for init in (ROOT / top).rglob("__init__.py")}
    return listed, found


def test_every_package_is_listed():
    listed, found = _package_dirs()
    assert found == listed


def test_every_data_file_of_a_package_is_in_its_package_data():
    patterns = SETUPTOOLS.get("package-data", {})
    for package in SETUPTOOLS["packages"]:
        folder = ROOT / package.replace(".", "/")
        data = [f.name for f in folder.iterdir() if f.is_file() and f.suffix != ".py"]
        missing = [name for name in data if not any(fnmatch.fnmatch(name, p) for p in patterns.get(package, []))]
        assert not missing, f"{package}: {missing} would be left out of the wheel"
