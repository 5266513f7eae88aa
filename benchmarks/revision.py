"""A package of the project as of another git revision, for benchmarks that time the code before
a change side by side with the working tree's."""

import importlib.util
import io
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def package_at_revision(rev: str, package: str):
    """The package ``package`` (a path such as "gear_core/compliance") as of git revision ``rev``,
    imported as <its dotted name>_at_rev from a temporary copy (its relative imports reach the
    working tree's gear_core)."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, package], check=True,
                             capture_output=True).stdout
    folder = Path(tempfile.mkdtemp()) / package
    tarfile.open(fileobj=io.BytesIO(archive)).extractall(folder.parents[package.count("/")], filter="data")
    name = package.replace("/", ".") + "_at_rev"
    spec = importlib.util.spec_from_file_location(name, folder / "__init__.py", submodule_search_locations=[str(folder)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module
