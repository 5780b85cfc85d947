# Sourced by scripts/test.sh and scripts/bootstrap.sh. cmake_generator BUILD_DIR prints the
# -G option for a new build directory: Ninja when it is installed, since it compiles the files of
# a layer while the layers below it still compile (Make waits for each library), which keeps
# both cores busy through the long Eigen files. An existing build directory keeps the generator
# it was made with (CMake refuses to switch), so nothing is printed for it.
cmake_generator() {
  if [[ ! -f $1/CMakeCache.txt ]] && command -v ninja >/dev/null; then
    echo "-G Ninja"
  fi
}
