"""Loading the library, its version, status codes, errors and filters."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import iseam
from iseam import ffi
from iseam.errors import Status, error_for_status

PACKAGE_ROOT = Path(iseam.__file__).resolve().parents[1]


def run_python(code, **env):
    """Runs code in a fresh interpreter that imports this very package."""
    environ = dict(os.environ, PYTHONPATH=str(PACKAGE_ROOT), **env)
    return subprocess.run([sys.executable, "-c", code], env=environ, capture_output=True, text=True, timeout=60)


def test_loaded_version_matches_the_header(library):
    assert iseam.version_number() == ffi.HEADER_VERSION_NUMBER
    assert iseam.version() == ".".join(map(str, ffi.HEADER_VERSION))
    assert iseam.__version__ == iseam.version()


def test_library_env_var_is_the_only_candidate_when_set(monkeypatch):
    monkeypatch.setenv("ISEAM_LIBRARY", "/nonexistent/libiseam.so")
    assert ffi.library_candidates() == ["/nonexistent/libiseam.so"]


def test_search_order_is_package_then_build_tree_then_system(monkeypatch):
    monkeypatch.delenv("ISEAM_LIBRARY", raising=False)
    candidates = ffi.library_candidates()
    package_dir = str(Path(ffi.__file__).resolve().parent)
    assert candidates[0].startswith(package_dir)
    build_tree = [i for i, c in enumerate(candidates) if "/build/lib/" in c]
    system = candidates.index("libiseam.so")
    assert build_tree and max(build_tree) < system  # run from the source tree: its build/lib is searched


def test_missing_library_raises_library_error_listing_what_was_tried():
    r = run_python("import iseam\n"
                   "try:\n    iseam.version()\n"
                   "except iseam.LibraryError as e:\n    print('LibraryError:', e)\n",
                   ISEAM_LIBRARY="/nonexistent/libiseam.so")
    assert r.returncode == 0, r.stderr
    assert "LibraryError" in r.stdout and "/nonexistent/libiseam.so (no such file)" in r.stdout


def test_a_library_that_is_not_iseam_is_refused():
    libc = "libc.so.6" if sys.platform.startswith("linux") else None
    if libc is None:
        pytest.skip("needs glibc")
    r = run_python("import iseam\n"
                   "try:\n    iseam.load_library('libc.so.6')\n"
                   "except iseam.LibraryError as e:\n    print('LibraryError:', e)\n")
    assert "LibraryError" in r.stdout and "lacks iseam_version_number" in r.stdout, r.stdout + r.stderr


@pytest.mark.parametrize("loaded,ok", [(100, True), (101, True), (199, True), (200, False), (99, False),
                                       (10100, False), (0, False)])
def test_version_compatibility_rule(loaded, ok):
    # Before 1.0 a minor release may break the ABI: only the same MAJOR.MINOR loads.
    assert ffi._compatible(loaded) is ok


def test_status_names_come_from_the_library(library):
    for status in Status:
        assert iseam.status_name(status) == f"ISEAM_STATUS_{status.name}"
    assert iseam.status_name(9999) == "ISEAM_STATUS_UNKNOWN"


def test_errors_carry_status_and_library_message(library, tmp_path):
    missing = tmp_path / "missing.ism"
    with pytest.raises(iseam.IoError) as info:
        iseam.StitchMap.load(missing)
    e = info.value
    assert e.status == Status.IO_ERROR
    assert str(missing) in e.message  # the library names the file
    assert "ISEAM_STATUS_IO_ERROR" in str(e)
    assert isinstance(e, OSError) and isinstance(e, iseam.Error)
    assert iseam.last_error() == e.message


def test_every_status_maps_to_its_own_error_class():
    classes = set()
    for status in Status:
        if status == Status.OK:
            continue
        e = error_for_status(status, "msg")
        assert isinstance(e, iseam.Error) and e.status == status and e.message == "msg"
        classes.add(type(e))
    assert len(classes) == len(Status) - 1
    assert isinstance(error_for_status(7, ""), ValueError)  # size mismatch
    assert isinstance(error_for_status(9, ""), MemoryError)
    assert type(error_for_status(12345, "x")) is iseam.Error


def test_filter_names_round_trip(library):
    for f in iseam.Filter:
        if f is iseam.Filter.INVALID:  # what accessors answer for NULL: no name, never accepted
            assert iseam.filter_name(f) is None and str(f) == "invalid"
            with pytest.raises(ValueError):
                iseam.filters.as_filter(f)
            continue
        name = iseam.filter_name(f)
        assert name == f.name.lower()
        assert iseam.filters.as_filter(name) is f
        assert str(f) == name
    assert iseam.filter_name(17) is None


def test_unknown_filter_name_raises_with_library_message(library):
    with pytest.raises(iseam.InvalidArgumentError, match="unknown filter 'trilinear'"):
        iseam.filters.as_filter("trilinear")
    with pytest.raises(ValueError):
        iseam.filters.as_filter(7)
    with pytest.raises(TypeError):
        iseam.filters.as_filter(1.5)


def test_format_sizes(library):
    assert [iseam.format_size(f) for f in iseam.Format] == [1, 2, 2, 4]
    assert iseam.format_size(99) == 0


def test_sized_structs_match_the_library(library):
    # init_struct() checks the struct_size that C writes against ctypes.sizeof.
    for init in ffi.SIZED_STRUCTS:
        s = ffi.init_struct(init)
        assert s.struct_size == ffi.ctypes.sizeof(type(s))


def test_functions_are_bound_as_plain_attributes(library):
    # The hot path must not go through __getattr__ (see ffi._LibraryWrapper).
    assert "iseam_stitch_map_apply" in vars(ffi.lib)
    with pytest.raises(AttributeError):
        ffi.lib.iseam_not_a_function


def test_modules_import_each_other_without_cycles():
    """The package's modules form an import DAG (a cycle forces imports into
    function bodies, where a missing name shows up only when called)."""
    import ast
    import pathlib

    package = pathlib.Path(iseam.__file__).parent
    graph = {}
    for path in package.glob("*.py"):
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module:
                deps.add(node.module.split(".")[0])
        graph[path.stem] = deps - {path.stem}
    state = {}

    def visit(name, trail):
        if state.get(name) == "done":
            return
        assert state.get(name) != "open", f"import cycle: {' -> '.join(trail + [name])}"
        state[name] = "open"
        for dep in sorted(graph.get(name, ())):
            visit(dep, trail + [name])
        state[name] = "done"

    assert "atlas" in graph and "mesh" in graph
    for name in sorted(graph):
        visit(name, [])
