# Shared by the engine end-to-end tests: skip (ctest: exit 77) with a clear message when the
# engine binary is absent; helpers to compare wall-force sums.
need_engine() {
  if ! command -v "$1" >/dev/null 2>&1; then
    echo "SKIP: '$1' is not installed ($2); .ci/run installs it (apt-get install $2), so this test runs in CI" >&2
    exit 77
  fi
}
# mpirun as root (CI containers) needs these; harmless otherwise.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
