# Sourced by the scripts that run a development tool (format.sh, tidy.sh).
# need_tool SCRIPT TOOL: stops with exit status 2, naming SCRIPT, when TOOL (an apt package of
# the same name) is not installed.
need_tool() {
  command -v "$2" >/dev/null && return 0
  echo "$1: $2 is not installed (apt-get install $2)" >&2
  exit 2
}
