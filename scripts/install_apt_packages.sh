#!/usr/bin/env bash
# Install the Debian packages listed in the given file that are not installed yet (idempotent).
# Uses sudo when not root; does nothing (and needs no network) when everything is present.
set -euo pipefail
list_file=${1:?usage: install_apt_packages.sh <package list>}
mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list_file" | grep -v '^$')
missing=()
for pkg in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done
if ((${#missing[@]} == 0)); then
  echo "apt: all ${#wanted[@]} packages present"
  exit 0
fi
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "apt: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
