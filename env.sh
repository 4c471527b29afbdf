# Source this file (". env.sh") for a shell in which the vtap venv, ROS 2 and vtap_interfaces work:
#   python -c "import rclpy, vtap_interfaces.msg"
# `make setup` must have run once. `make env` opens such a shell for you.
_vtap_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export VIRTUAL_ENV="$_vtap_root/.venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
# ament_index lookups raise when AMENT_PREFIX_PATH is unset; the ROS wheels and our packages live in the venv prefix.
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
# Keep ROS traffic on this machine unless the user chose otherwise.
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export RERUN_TELEMETRY_ENABLED=false
# The wheels' bootstrapper re-executes Python once with LD_LIBRARY_PATH set; a guard inherited from another venv would skip that.
unset _ROS_WHEELS_BOOTSTRAP_COMPLETE
PS1="(vtap) ${PS1:-\$ }"
unset _vtap_root
