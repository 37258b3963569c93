cmake_minimum_required(VERSION 3.21)
project(swarm_msgs)

# --- Make the pip-installed ROS 2 wheels usable from CMake -------------------
# The wheels put their share/ (CMake configs, ament index) and lib/ under the
# environment prefix (venv, or pip's isolated build env). Find that prefix via
# a Python module that lives there, and tell CMake + ament's index about it.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
if(NOT DEFINED ROS_WHEELS_PREFIX)
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
      "import pathlib, rosidl_generator_py as m; print(pathlib.Path(m.__file__).resolve().parents[4])"
    OUTPUT_VARIABLE ROS_WHEELS_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE
    COMMAND_ERROR_IS_FATAL ANY)
endif()
message(STATUS "ROS wheels prefix: ${ROS_WHEELS_PREFIX}")
list(PREPEND CMAKE_PREFIX_PATH "${ROS_WHEELS_PREFIX}")
# ament_index_get_resources() (used to discover typesupports) reads this env var
set(ENV{AMENT_PREFIX_PATH} "${ROS_WHEELS_PREFIX}")

# When built by scikit-build-core: put the generated Python package straight
# into the wheel's platlib (site-packages); everything else (lib/*.so, share/,
# include/) goes under CMAKE_INSTALL_PREFIX = the wheel's data dir = sys.prefix.
if(DEFINED SKBUILD_PLATLIB_DIR)
  set(PYTHON_INSTALL_DIR "${SKBUILD_PLATLIB_DIR}")
endif()

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/RabReading.msg"
  "msg/RangeAndBearing.msg"
  "msg/RabData.msg"
  "msg/Actuation.msg"
  "msg/Bundle.msg"
  "msg/AgentStatus.msg"
  "msg/SwarmState.msg"
  "msg/SwarmEvent.msg"
  "msg/PayloadForces.msg"
  "srv/PlanGrasp.srv"
  DEPENDENCIES std_msgs geometry_msgs
)

# The wheels were built in a manylinux container; their exported
# *__rosidl_generator_py targets carry that container's include dirs
# (/opt/python/cp311-cp311/...), which do not exist here -> CMake generate
# error. Point them at this interpreter's Python and NumPy headers instead.
get_property(_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_t IN LISTS _imported)
  if(_t MATCHES "__rosidl_generator_py$")
    set_target_properties(${_t} PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
