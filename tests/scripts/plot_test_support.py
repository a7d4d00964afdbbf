"""Helpers shared by the tests of the plotting scripts: running a script as
a subprocess with a private matplotlib configuration, running `ceres_gait
plot` on a directory, reading a PNG's size from its header, and loading a
script as a module without writing bytecode next to it."""

import importlib.util
import os
import struct
import subprocess
import sys
import tempfile

PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") \
    else sys.executable
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def run_script(script, *args):
    """Runs `script` with `args`; returns the CompletedProcess (text)."""
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    with tempfile.TemporaryDirectory(prefix="mplconfig-") as config:
        env["MPLCONFIGDIR"] = config
        return subprocess.run([PYTHON, script] + list(args),
                              capture_output=True, text=True, timeout=300,
                              env=env)


def run_ceres_gait_plot(directory, scripts_dir):
    """`ceres_gait plot directory` ($CERES_GAIT_BINARY, as ctest sets it)
    with the scripts of `scripts_dir`; the CompletedProcess (text), or None
    when $CERES_GAIT_BINARY is not set."""
    binary = os.environ.get("CERES_GAIT_BINARY", "")
    if not binary:
        return None
    env = dict(os.environ, CERES_GAIT_SCRIPTS_DIR=scripts_dir)
    return subprocess.run([binary, "plot", directory], capture_output=True,
                          text=True, timeout=300, env=env)


def png_size(path):
    """(width, height) of the PNG at path; AssertionError if it is none."""
    with open(path, "rb") as f:
        head = f.read(33)
    if len(head) < 33 or head[:8] != PNG_SIGNATURE:
        raise AssertionError(f"{path} is not a PNG")
    length, chunk = struct.unpack(">I4s", head[8:16])
    if chunk != b"IHDR" or length != 13:
        raise AssertionError(f"{path} does not start with an IHDR chunk")
    return struct.unpack(">II", head[16:24])


def load_module(name, script):
    """The script at path `script` imported as module `name`."""
    spec = importlib.util.spec_from_file_location(name, script)
    module = importlib.util.module_from_spec(spec)
    dont_write_bytecode = sys.dont_write_bytecode
    sys.dont_write_bytecode = True  # no __pycache__ next to the script
    try:
        spec.loader.exec_module(module)
    finally:
        sys.dont_write_bytecode = dont_write_bytecode
    return module
