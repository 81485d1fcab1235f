# Shared setup of the bench scripts (sourced): `bench_setup "$@"` sets
#   exe   the executable: $MULTIZOOM, else build/multizoom of this repository (built if missing);
#   work  the working folder: the first argument (created), else a temporary folder removed on exit.
bench_repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

bench_setup() {
  exe=${MULTIZOOM:-$bench_repo/build/multizoom}
  if [[ -z "${MULTIZOOM:-}" && ! -x "$exe" ]]; then
    cmake -S "$bench_repo" -B "$bench_repo/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$bench_repo/build" -j"${MULTIZOOM_JOBS:-2}" --target multizoom >/dev/null
  fi
  if [[ $# -ge 1 ]]; then
    work=$(mkdir -p "$1" && cd "$1" && pwd)
  else
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
  fi
}
