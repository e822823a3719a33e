# SPDX-License-Identifier: MIT
# Sourced by the set-up scripts: install_missing TAG PACKAGE... installs the Debian packages
# that are not installed yet (as root: `apt-get update` once, then `apt-get install -y`),
# adding the arm64 architecture first if an arm64 package (name:arm64) is among them.
install_missing() {
  local tag=$1 p
  shift
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "$tag: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "$tag: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 2
  fi
  export DEBIAN_FRONTEND=noninteractive
  for p in "${missing[@]}"; do
    if [[ $p == *:arm64 ]] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
      dpkg --add-architecture arm64
    fi
  done
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
}
