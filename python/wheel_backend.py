"""The PEP 517 build backend of `pip install .` (issue 25): builds the `sssval` extension
module with CMake and packs it into a wheel.

Standard library only, so that `pip install .` needs nothing beyond Debian's python3-pip,
cmake and the packages `make deps` lists; nothing is downloaded. The CMake build directory is
`build/` of the source tree (the README's), reused when it is configured, or the one given by
`pip install . --config-settings build-dir=DIR` or the SSSVAL_BUILD_DIR environment variable.
"""

import base64
import hashlib
import os
import re
import subprocess
import sys
import sysconfig
import zipfile

NAME = "sssval"
SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _version():
    with open(os.path.join(SOURCE_DIR, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(sssval VERSION ([0-9.]+)", f.read())
    if not m:
        raise RuntimeError("CMakeLists.txt: no project(sssval VERSION ...) line")
    return m.group(1)


def _build_dir(config_settings):
    given = (config_settings or {}).get("build-dir") or os.environ.get("SSSVAL_BUILD_DIR")
    return os.path.abspath(given or os.path.join(SOURCE_DIR, "build"))


def _build_extension(build_dir):
    """Configures build_dir when it is not, builds the module and returns its path."""
    if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
        subprocess.run(["cmake", "-S", SOURCE_DIR, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                        f"-DPython_EXECUTABLE={sys.executable}"], check=True,
                       stdout=sys.stderr)
    subprocess.run(["cmake", "--build", build_dir, "--target", "sssval_python", "-j",
                    str(os.cpu_count() or 2)], check=True, stdout=sys.stderr)
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    module = os.path.join(build_dir, "python", NAME + suffix)
    if not os.path.isfile(module):
        raise RuntimeError(f"{module}: not built; the build directory's Python is not this "
                           f"interpreter ({sys.executable}, extension suffix {suffix})")
    return module


def _wheel_tag():
    impl = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform = re.sub(r"[-.]", "_", sysconfig.get_platform())
    return f"{impl}-{impl}-{platform}"


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _metadata(version):
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {version}\n"
            "Summary: subsurface-scattering profiles against Monte Carlo ground truth\n"
            "Requires-Python: >=3.9\nRequires-Dist: numpy\n")


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    version = _version()
    module = _build_extension(_build_dir(config_settings))
    tag = _wheel_tag()
    dist_info = f"{NAME}-{version}.dist-info"
    files = {
        os.path.basename(module): open(module, "rb").read(),
        f"{dist_info}/METADATA": _metadata(version).encode(),
        f"{dist_info}/WHEEL": (f"Wheel-Version: 1.0\nGenerator: sssval wheel_backend\n"
                               f"Root-Is-Purelib: false\nTag: {tag}\n").encode(),
        f"{dist_info}/top_level.txt": f"{NAME}\n".encode(),
    }
    record = [_record_line(name, data) for name, data in files.items()]
    record.append(f"{dist_info}/RECORD,,")
    files[f"{dist_info}/RECORD"] = ("\n".join(record) + "\n").encode()
    wheel_name = f"{NAME}-{version}-{tag}.whl"
    partial = os.path.join(wheel_directory, wheel_name + ".partial")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as wheel:
        for name, data in files.items():
            wheel.writestr(name, data)
    os.replace(partial, os.path.join(wheel_directory, wheel_name))  # never a half-written wheel
    return wheel_name


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    dist_info = f"{NAME}-{_version()}.dist-info"
    os.makedirs(os.path.join(metadata_directory, dist_info), exist_ok=True)
    with open(os.path.join(metadata_directory, dist_info, "METADATA"), "w",
              encoding="utf-8") as f:
        f.write(_metadata(_version()))
    return dist_info
