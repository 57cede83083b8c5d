# Source me (bash or sh): the environment of the suite, the venv plus the built ros_ws.
# `--no-workspace` sets up the venv and ROS only (used by setup before the first build).
_fc_root=$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)
export VIRTUAL_ENV="$_fc_root/.venv"
case ":$PATH:" in *":$VIRTUAL_ENV/bin:"*) ;; *) export PATH="$VIRTUAL_ENV/bin:$PATH" ;; esac
if [ "${ROS_DISTRO:-}" != jazzy ]; then
  # ROS 2 from the wheels: the venv is the ROS prefix.
  export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
fi
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# The model's matrices are small (6x6 .. 50x50): multi-threaded BLAS only spins, and on a
# shared machine it makes a static solve ~30x slower (measured on the clamp planner).
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$_fc_root/ros_ws/log/ros}"
if [ "${1:-}" != --no-workspace ] && [ -f "$_fc_root/ros_ws/install/local_setup.sh" ]; then
  COLCON_CURRENT_PREFIX="$_fc_root/ros_ws/install" . "$_fc_root/ros_ws/install/local_setup.sh"
fi
unset _fc_root
