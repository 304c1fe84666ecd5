"""The bindings cannot drift from include/iseam/iseam.h: every ISEAM_API
function, every struct and every enum of the header is parsed here and
compared with iseam.ffi, types included. Needs no library."""

import ctypes
import re

import pytest

from iseam import ffi
from iseam.errors import Status
from iseam.filters import Filter
from iseam.images import Format
from iseam.runtime import DeviceType

from conftest import HEADER


def header_text():
    text = HEADER.read_text()
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)  # comments, which hold example calls
    return re.sub(r"//[^\n]*", " ", text)


FUNCTION_RE = re.compile(r"ISEAM_API\s+([^;(#]*?)\b(iseam_\w+)\s*\(([^;]*?)\)\s*;", re.S)
STRUCT_RE = re.compile(r"typedef\s+struct\s+(iseam_\w+)\s*\{(.*?)\}\s*\1\s*;", re.S)
ENUM_RE = re.compile(r"typedef\s+enum\s+(iseam_\w+)\s*\{(.*?)\}\s*\1\s*;", re.S)
OPAQUE_RE = re.compile(r"typedef\s+struct\s+(iseam_\w+)\s+\1\s*;")


def header_functions():
    return {name: (ret.strip(), params.strip()) for ret, name, params in FUNCTION_RE.findall(header_text())}


def base_ctype(name):
    scalars = {
        "char": ctypes.c_char, "double": ctypes.c_double, "float": ctypes.c_float, "int": ctypes.c_int,
        "unsigned": ctypes.c_uint, "uint8_t": ctypes.c_uint8, "uint32_t": ctypes.c_uint32, "uint64_t": ctypes.c_uint64, "int32_t": ctypes.c_int32,
        "size_t": ctypes.c_size_t, "iseam_status": ctypes.c_int, "iseam_filter": ctypes.c_int,
        "iseam_format": ctypes.c_int, "iseam_device_type": ctypes.c_int, "iseam_progress_fn": ffi.ProgressFn,
        "iseam_allocate_fn": ffi.AllocateFn, "iseam_deallocate_fn": ffi.DeallocateFn,
    }
    if name in scalars:
        return scalars[name]
    if name in ffi.STRUCTS:
        return ffi.STRUCTS[name]
    handles = {"iseam_mesh": ffi.MeshRef, "iseam_atlas": ffi.AtlasRef, "iseam_stitch_map": ffi.StitchMapRef,
               "iseam_runtime": ffi.RuntimeRef, "iseam_device_map": ffi.DeviceMapRef}
    if name in handles:
        return handles[name]._type_
    raise AssertionError(f"the test does not know the C type {name!r}: teach base_ctype() and ffi.py about it")


def ctype_of(decl):
    """The ctypes type of a C type as written in the header ("const iseam_mesh_desc*")."""
    decl = re.sub(r"\bconst\b", " ", decl).strip()
    stars = decl.count("*")
    base = decl.replace("*", "").strip()
    if base == "void":
        return None if stars == 0 else ctypes.c_void_p if stars == 1 else ctypes.POINTER(ctypes.c_void_p)
    t = base_ctype(base)
    if stars and t is ctypes.c_char:
        t, stars = ctypes.c_char_p, stars - 1
    for _ in range(stars):
        t = ctypes.POINTER(t)
    return t


def same_type(declared, expected, allow_void_pointer):
    if declared is expected:
        return True
    # Pointers returned for the binding to wrap as numpy views (or to free) are declared void*.
    is_pointer = expected is ctypes.c_char_p or (isinstance(expected, type) and issubclass(expected, ctypes._Pointer))
    return allow_void_pointer and declared is ctypes.c_void_p and is_pointer


def split_param(param):
    m = re.match(r"^(.*?[\s*])(\w+)$", param.strip(), re.S)
    assert m, f"cannot parse parameter {param!r}"
    return m.group(1).strip(), m.group(2)


def test_header_is_parsed():
    # Guards the regexes: a header the parser no longer reads must not pass as "no functions".
    functions = header_functions()
    assert len(functions) >= 40
    assert "iseam_stitch_map_apply" in functions and "iseam_version_number" in functions


def test_every_header_function_is_declared_in_the_bindings():
    missing = sorted(set(header_functions()) - set(ffi.FUNCTIONS))
    assert not missing, f"declared in iseam.h but not in iseam/ffi.py FUNCTIONS: {missing}"


def test_bindings_declare_no_function_the_header_lacks():
    extra = sorted(set(ffi.FUNCTIONS) - set(header_functions()))
    assert not extra, f"declared in iseam/ffi.py but gone from iseam.h: {extra}"


@pytest.mark.parametrize("name", sorted(header_functions()))
def test_function_signature_matches_header(name):
    ret, params = header_functions()[name]
    restype, argtypes = ffi.FUNCTIONS[name]
    expected_ret = ctype_of(ret)
    if ret.strip() == "iseam_status":
        assert restype is ffi._STATUS, f"{name} returns iseam_status: declare it _STATUS so errors raise"
    else:
        assert same_type(restype, expected_ret, allow_void_pointer=True), \
            f"{name}: restype {restype} but the header returns {ret}"
    params = [] if params in ("void", "") else [p for p in params.split(",")]
    assert len(argtypes) == len(params), f"{name}: {len(argtypes)} argtypes for {len(params)} parameters"
    for i, (declared, param) in enumerate(zip(argtypes, params)):
        ctype, pname = split_param(param)
        assert same_type(declared, ctype_of(ctype), allow_void_pointer=ctype.strip().startswith(("const void",
                                                                                                   "void"))), \
            f"{name}: parameter {i} ({param.strip()}) declared as {declared}"


def array_length(text):
    """An array's length: a number, or a macro #defined to one in the header."""
    if text.isdigit():
        return int(text)
    plus = re.fullmatch(r"(\w+)\s*\+\s*(\d+)", text)  # MACRO + n
    if plus:
        return array_length(plus.group(1)) + int(plus.group(2))
    m = re.search(rf"#define\s+{text}\s+(\d+)u?\b", header_text())
    assert m, f"array length {text}: no #define of it in iseam.h"
    return int(m.group(1))


def header_structs():
    out = {}
    for name, body in STRUCT_RE.findall(header_text()):
        fields = []
        for decl in body.split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            array = re.match(r"^(.*?[\s*])(\w+)\s*\[(\w+(?:\s*\+\s*\d+)?)\]$", decl)  # x[256], x[ISEAM_MAX + 1]
            if array:
                fields.append((array.group(2), (array.group(1).strip(), array_length(array.group(3)))))
                continue
            m = re.match(r"^(.*?[\s*])(\w+(?:\s*,\s*\w+)*)$", decl)
            assert m, f"{name}: cannot parse field {decl!r}"
            for field in m.group(2).split(","):
                fields.append((field.strip(), m.group(1).strip()))
        out[name] = fields
    return out


def test_every_header_struct_is_declared_in_the_bindings():
    structs = header_structs()
    assert "iseam_image" in structs and "iseam_build_options" in structs
    assert sorted(structs) == sorted(ffi.STRUCTS)


@pytest.mark.parametrize("name", sorted(header_structs()))
def test_struct_layout_matches_header(name):
    fields = header_structs()[name]
    declared = ffi.STRUCTS[name]._fields_
    assert [f for f, _ in declared] == [f for f, _ in fields], f"{name}: field names or order differ"
    for (fname, ftype), (cname, ctype) in zip(declared, fields):
        if isinstance(ctype, tuple):  # a fixed-size array
            element, length = ctype
            assert issubclass(ftype, ctypes.Array) and ftype._length_ == length, f"{name}.{fname}: not [{length}]"
            assert ftype._type_ is ctype_of(element), f"{name}.{fname}: element type differs"
        else:
            assert ftype is ctype_of(ctype), f"{name}.{fname}: declared {ftype}, header says {ctype}"


def test_every_opaque_handle_has_a_ref_type():
    opaque = set(OPAQUE_RE.findall(header_text()))
    assert {"iseam_mesh", "iseam_atlas", "iseam_stitch_map"} <= opaque
    for name in opaque:
        base_ctype(name)  # raises for a handle the bindings do not know


ENUM_PREFIXES = {"iseam_status": "ISEAM_STATUS_", "iseam_filter": "ISEAM_FILTER_", "iseam_format": "ISEAM_FORMAT_",
                 "iseam_device_type": "ISEAM_DEVICE_"}


def test_every_header_enum_is_checked():
    assert sorted(dict(ENUM_RE.findall(header_text()))) == sorted(ENUM_PREFIXES)


@pytest.mark.parametrize("c_name,py_enum", [("iseam_status", Status), ("iseam_filter", Filter),
                                            ("iseam_format", Format), ("iseam_device_type", DeviceType)])
def test_enum_values_match_header(c_name, py_enum):
    enums = dict(ENUM_RE.findall(header_text()))
    values = {}
    for item in enums[c_name].split(","):
        item = item.strip()
        if item:
            key, value = (s.strip() for s in item.split("="))
            values[key] = int(value, 0)
    prefix = ENUM_PREFIXES[c_name]
    values = {k[len(prefix):]: v for k, v in values.items() if k != prefix + "MAX_ENUM"}
    assert values == {m.name: m.value for m in py_enum}


def test_header_version_matches_bindings():
    text = HEADER.read_text()
    version = tuple(int(re.search(rf"#define ISEAM_VERSION_{part}\s+(\d+)", text).group(1))
                    for part in ("MAJOR", "MINOR", "PATCH"))
    assert version == ffi.HEADER_VERSION
