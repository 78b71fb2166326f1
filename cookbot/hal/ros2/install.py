"""Set up ROS 2 Jazzy for the ``ros2`` backend in this Python environment (``cookbot ros2 setup``).

rclpy, Fast DDS and the common message packages come as wheels with the
``ros2`` extra. The controller and planner interfaces a PR2 speaks are not
packaged there, so they are built here from their upstream interface files
(``interfaces/``, copied verbatim, so the type hashes match the real packages)
with the pip-installed rosidl generators, cmake and a C++ compiler, and
installed into this environment's prefix, where the wheels' bootstrapper
already points ``LD_LIBRARY_PATH``. A package whose inputs are unchanged is
not rebuilt. Where a system ROS 2 Jazzy is sourced, nothing is built.
"""

from __future__ import annotations

import glob
import hashlib
import importlib.metadata
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from cookbot.errors import CookbotError

INTERFACES = Path(__file__).resolve().parent / "interfaces"


@dataclass(frozen=True)
class InterfacePackage:
    """An upstream interface package, or the part of it cookbot uses, and where it comes from."""

    name: str
    version: str
    source: str
    dependencies: tuple[str, ...]
    check: str  # a type that must import and load its C type support once built

    @property
    def files(self) -> list[str]:
        return sorted(str(p.relative_to(INTERFACES / self.name)) for p in (INTERFACES / self.name).rglob("*")
                      if p.suffix in (".msg", ".srv", ".action"))


#: In build order: moveit_msgs needs object_recognition_msgs.
PACKAGES = (
    InterfacePackage("control_msgs", "5.8.0", "ros-controls/control_msgs jazzy f901df2 (BSD-3-Clause)",
                     ("action_msgs", "builtin_interfaces", "geometry_msgs", "std_msgs", "trajectory_msgs"),
                     "control_msgs.action.FollowJointTrajectory"),
    InterfacePackage("object_recognition_msgs", "2.0.0",
                     "wg-perception/object_recognition_msgs ros2 c31772f (BSD)", (),
                     "object_recognition_msgs.msg.ObjectType"),
    InterfacePackage("moveit_msgs", "2.6.0", "moveit/moveit_msgs ros2 ec3ba4b (BSD-3-Clause)",
                     ("builtin_interfaces", "geometry_msgs", "object_recognition_msgs", "sensor_msgs", "shape_msgs",
                      "std_msgs", "trajectory_msgs"),
                     "moveit_msgs.srv.GetPositionIK"),
)

_PACKAGE_XML = """<?xml version="1.0"?>
<package format="3">
  <name>{name}</name>
  <version>{version}</version>
  <description>The interfaces cookbot uses from {source}, built by cookbot ros2 setup</description>
  <maintainer email="cookbot@example.com">cookbot</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
{depends}
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export><build_type>ament_cmake</build_type></export>
</package>
"""

_CMAKE = """cmake_minimum_required(VERSION 3.10)
project({name})
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
{finds}
rosidl_generate_interfaces(${{PROJECT_NAME}}
{files}
{dependencies})
ament_export_dependencies(rosidl_default_runtime)
ament_package()
"""


def system_ros() -> Path | None:
    """The sourced system ROS 2 Jazzy's prefix (``/opt/ros/jazzy``), if there is one."""
    if os.environ.get("ROS_DISTRO") != "jazzy":
        return None
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix and Path(prefix, "share", "rclpy").is_dir() and not prefix.startswith(sys.prefix):
            return Path(prefix)
    return None


def _missing_prerequisite() -> str | None:
    if sys.version_info[:2] != (3, 11):
        return f"the ROS 2 Jazzy wheels are for Python 3.11, this is {sys.version.split()[0]}"
    if importlib.util.find_spec("rclpy") is None:
        return "rclpy is not installed: pip install -e '.[ros2]' first"
    for tool in ("cmake", "make", "g++"):
        if shutil.which(tool) is None:
            return f"{tool} not found on PATH: it builds the interfaces (e.g. apt-get install cmake make g++)"
    if not os.access(sys.prefix, os.W_OK):
        return f"cannot write to {sys.prefix}: run it in a virtual environment of your own"
    include = sysconfig.get_paths()["include"]
    if not Path(include, "Python.h").exists():
        return f"Python.h is missing in {include}: install the Python development headers (python3-dev)"
    return None


def _patch_exports(prefix: Path) -> int:
    """Point the wheels' cmake exports at this Python: they were built in a manylinux image whose
    include paths (``/opt/python/cp311-cp311/...``) make cmake fail at generate time."""
    import numpy

    python_include, numpy_include = sysconfig.get_paths()["include"], numpy.get_include()
    patched = 0
    for name in glob.glob(str(prefix / "share" / "*" / "cmake" / "*.cmake")):
        text = Path(name).read_text()
        if "/opt/python/" not in text:
            continue
        new = re.sub(r"/opt/python/[^/;\"]+/lib/python3\.\d+/site-packages/numpy/_core/include", numpy_include, text)
        new = re.sub(r"/opt/python/[^/;\"]+/include/python3\.\d+", python_include, new)
        if new != text:
            Path(name).write_text(new)
            patched += 1
    return patched


def _write_sources(package: InterfacePackage, folder: Path) -> None:
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(INTERFACES / package.name, folder)
    depends = "\n".join(f"  <depend>{d}</depend>" for d in package.dependencies)
    (folder / "package.xml").write_text(_PACKAGE_XML.format(name=package.name, version=package.version,
                                                            source=package.source, depends=depends))
    (folder / "CMakeLists.txt").write_text(_CMAKE.format(
        name=package.name, finds="\n".join(f"find_package({d} REQUIRED)" for d in package.dependencies),
        files="\n".join(f"  {f}" for f in package.files),
        dependencies=f"  DEPENDENCIES {' '.join(package.dependencies)}\n" if package.dependencies else ""))


def _key(package: InterfacePackage) -> str:
    """What a build depends on: the interface files, the generators' versions and this installer."""
    digest = hashlib.sha256(Path(__file__).read_bytes())
    for name in package.files:
        digest.update(name.encode() + (INTERFACES / package.name / name).read_bytes())
    for distribution in ("ros-rosidl-generator-py", "ros-rosidl-typesupport-fastrtps-c", "ros-rclpy"):
        try:
            digest.update(importlib.metadata.version(distribution).encode())
        except importlib.metadata.PackageNotFoundError:
            pass
    return digest.hexdigest()


def _load_error(type_path: str) -> str | None:
    """Why the type does not import or its C type support does not load (None: it does), tried in a fresh
    interpreter (this one may have cached a failed import)."""
    module, name = type_path.rsplit(".", 1)
    code = (f"from rclpy.type_support import check_for_type_support\nfrom {module} import {name}\n"
            f"check_for_type_support({name})")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    return None if done.returncode == 0 else (done.stderr.strip().splitlines() or ["no output"])[-1]


def _run(command: list[str], log: Path, env: dict[str, str], what: str) -> None:
    with open(log, "w") as out:
        done = subprocess.run(command, stdout=out, stderr=subprocess.STDOUT, env=env)
    if done.returncode != 0:
        raise CookbotError(f"{what} failed (exit status {done.returncode}); its output is in {log}")


def build(package: InterfacePackage, prefix: Path, work: Path, say: Callable[[str], None]) -> bool:
    """Build and install one interface package into ``prefix`` unless it is there, built from the same
    inputs; whether it was built."""
    stamp = prefix / "share" / package.name / "cookbot-build-key"
    key = _key(package)
    if stamp.is_file() and stamp.read_text() == key and _load_error(package.check) is None:
        say(f"{package.name}: up to date")
        return False
    say(f"{package.name}: building {len(package.files)} interfaces from {package.source}")
    source, binary = work / "src" / package.name, work / "build" / package.name
    _write_sources(package, source)
    shutil.rmtree(binary, ignore_errors=True)
    binary.mkdir(parents=True)
    # rosidl finds its type supports through the ament index at configure time.
    env = {**os.environ, "AMENT_PREFIX_PATH": str(prefix), "CMAKE_PREFIX_PATH": str(prefix),
           "PATH": f"{prefix / 'bin'}{os.pathsep}{os.environ.get('PATH', '')}"}
    _run(["cmake", "-S", str(source), "-B", str(binary), "-DCMAKE_BUILD_TYPE=Release", "-DBUILD_TESTING=OFF",
          f"-DCMAKE_INSTALL_PREFIX={prefix}", f"-DCMAKE_PREFIX_PATH={prefix}", f"-DPython3_EXECUTABLE={sys.executable}"],
         work / f"{package.name}-configure.log", env, f"configuring {package.name}")
    _run(["cmake", "--build", str(binary), "-j", str(os.cpu_count() or 1)], work / f"{package.name}-build.log", env,
         f"building {package.name}")
    _run(["cmake", "--install", str(binary)], work / f"{package.name}-install.log", env, f"installing {package.name}")
    error = _load_error(package.check)
    if error:
        raise CookbotError(f"{package.name} was built but {package.check} does not load ({error}); see the logs "
                           f"in {work}")
    stamp.write_text(key)
    return True


def setup(work: Path, say: Callable[[str], None]) -> None:
    """Make every interface the ``ros2`` backend and ``cookbot sim serve`` use importable here."""
    ros = system_ros()
    if ros is not None:
        missing = [p.name for p in PACKAGES if importlib.util.find_spec(p.name) is None]
        if missing:
            raise CookbotError(f"the sourced ROS 2 Jazzy ({ros}) lacks {', '.join(missing)}: "
                               f"apt-get install {' '.join('ros-jazzy-' + m.replace('_', '-') for m in missing)}")
        say(f"using the sourced ROS 2 Jazzy at {ros}; nothing to build")
        return
    problem = _missing_prerequisite()
    if problem:
        raise CookbotError(problem)
    prefix = Path(sys.prefix)
    try:
        work.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise CookbotError(f"--work {work}: cannot create it ({err.strerror})") from None
    patched = _patch_exports(prefix)
    if patched:
        say(f"pointed {patched} cmake export file(s) of the ROS wheels at this Python")
    for package in PACKAGES:
        build(package, prefix, work, say)
    say("ROS 2 Jazzy is ready for --backend ros2 and cookbot sim serve")
