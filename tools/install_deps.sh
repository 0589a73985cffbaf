#!/bin/sh
# Installs exactly the Debian packages among "$@" that are missing:
# with apt-get as root, or through sudo; with neither, prints the command and stops.
missing=""
for pkg in "$@"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $pkg"
  fi
done
[ -z "$missing" ] && exit 0
echo "famvr: installing missing Debian packages:$missing"
if [ "$(id -u)" = "0" ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
elif command -v sudo >/dev/null 2>&1; then
  sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
else
  echo "famvr: not root and no sudo; run as root:" >&2
  echo "  apt-get install$missing" >&2
  exit 1
fi
