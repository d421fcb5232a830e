#!/usr/bin/env bash
# ctest package_install_and_consume (registered by cmake/oic_install.cmake): installs a build into a temporary
# prefix, checks what was installed, builds examples/decode.c against it once through find_package (the
# examples/ project) and once through pkg-config, runs both on a conformance stream, a stream with cameras made
# by the installed oicenc, a bad stream and a missing file. Writes only under its temporary directory (and
# cmake --install's install_manifest.txt in the build directory).
set -euo pipefail

tools=1 sanitize=""
while (($# > 0)); do
  case $1 in
    --build) build=$2 ;;
    --source) source=$2 ;;
    --cc) cc=$2 ;;
    --cxx) cxx=$2 ;;
    --generator) generator=$2 ;;
    --make) make_program=$2 ;;
    --libdir) libdir=$2 ;;
    --version) version=$2 ;;
    --sanitize) sanitize=$2 ;;
    --stream) stream=$2 ;;
    --voxels) voxels=$2 ;;
    --bad) bad=$2 ;;
    --tools) tools=$2 ;;
    *) echo "package_test: unknown argument $1" >&2; exit 2 ;;
  esac
  shift 2
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/oic-package-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

fail() {
  echo "package_test: FAIL: $*" >&2
  exit 1
}

echo "== cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "install"; }

expected=(
  "include/oic/oic.h" "include/oic/oic.hpp"
  "$libdir/liboic.so.$version" "$libdir/liboic.so.${version%%.*}" "$libdir/liboic.so"
  "$libdir/cmake/oic/oicConfig.cmake" "$libdir/cmake/oic/oicConfigVersion.cmake" "$libdir/cmake/oic/oicTargets.cmake"
  "$libdir/pkgconfig/oic.pc" "share/doc/oic/LICENSE"
)
if [ "$tools" = 1 ]; then expected+=("bin/oicenc" "bin/oicdec" "$libdir/oic/oic_oiio.so"); fi
for f in "${expected[@]}"; do
  [ -e "$prefix/$f" ] || fail "cmake --install did not install $f"
done
[ "$(readlink "$prefix/$libdir/liboic.so")" = "liboic.so.${version%%.*}" ] || fail "liboic.so does not link to the soname"
# The C++ in-tree libraries stay in-tree.
if find "$prefix" -name '*.a' | grep -q .; then fail "a static archive was installed: $(find "$prefix" -name '*.a')"; fi

# Sanitizer builds: the example is instrumented like the library (the package itself adds the runtime at link).
cflags="-Wall -Wextra -Werror"
if [ -n "$sanitize" ]; then cflags="$cflags -fsanitize=$sanitize -fno-omit-frame-pointer -fno-sanitize-recover=all"; fi

echo "== find_package: examples/ against $prefix"
CC=$cc cmake -S "$source/examples" -B "$tmp/cmake-build" -G "$generator" -DCMAKE_MAKE_PROGRAM="$make_program" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_FLAGS="$cflags" -DCMAKE_BUILD_TYPE=Debug >"$tmp/configure.log" 2>&1 ||
  { cat "$tmp/configure.log"; fail "configuring examples/"; }
grep -q "^oic_DIR:PATH=$prefix/$libdir/cmake/oic$" "$tmp/cmake-build/CMakeCache.txt" ||
  fail "find_package found another oic: $(grep '^oic_DIR' "$tmp/cmake-build/CMakeCache.txt")"
cmake --build "$tmp/cmake-build" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "building examples/"; }
cmake_decode=$tmp/cmake-build/decode

echo "== pkg-config: cc examples/decode.c"
export PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
[ "$(pkg-config --modversion oic)" = "$version" ] || fail "pkg-config --modversion oic is $(pkg-config --modversion oic)"
# shellcheck disable=SC2046,SC2086 # pkg-config's output and cflags are lists of words
"$cc" -std=c11 $cflags "$source/examples/decode.c" -o "$tmp/decode-pc" $(pkg-config --cflags --libs oic) ||
  fail "building examples/decode.c with pkg-config's flags: $(pkg-config --cflags --libs oic)"
# As the README has it: no LD_LIBRARY_PATH, the flags from pkg-config make a program that finds liboic.
pc_decode() { env -u LD_LIBRARY_PATH "$tmp/decode-pc" "$@"; }

echo "== the C++ header compiles from the prefix alone"
echo '#include <oic/oic.hpp>
int main() { return oic::api::DefaultLimits().max_depth == 16 ? 0 : 1; }' >"$tmp/hpp.cc"
# shellcheck disable=SC2046,SC2086
"$cxx" -std=c++20 $cflags "$tmp/hpp.cc" -o "$tmp/hpp" $(pkg-config --cflags --libs oic) || fail "oic.hpp"
env -u LD_LIBRARY_PATH "$tmp/hpp" || fail "oic::api::DefaultLimits().max_depth is not 16"

run_both() {  # run_both NAME ARGS...: each binary's stdout in $tmp/NAME.{cmake,pc}.out, stderr in .err
  local name=$1
  shift
  set +e
  "$cmake_decode" "$@" >"$tmp/$name.cmake.out" 2>"$tmp/$name.cmake.err"
  cmake_rc=$?
  pc_decode "$@" >"$tmp/$name.pc.out" 2>"$tmp/$name.pc.err"
  pc_rc=$?
  set -e
}

echo "== both decode $(basename "$stream") ($voxels voxels)"
run_both good "$stream"
for build_kind in cmake pc; do
  rc_var=${build_kind}_rc
  [ "${!rc_var}" = 0 ] || fail "$build_kind build: exit ${!rc_var}: $(cat "$tmp/good.$build_kind.err")"
  out=$tmp/good.$build_kind.out
  grep -qx "voxels: $voxels" "$out" || fail "$build_kind build: no 'voxels: $voxels' in: $(cat "$out")"
  grep -qx "level 0: 1" "$out" || fail "$build_kind build: no 'level 0: 1'"
  grep -qx "level 6: $voxels" "$out" || fail "$build_kind build: the last level is not the voxels"
  grep -qx "cameras: 0" "$out" || fail "$build_kind build: cameras"
  grep -qx "format: 1.0, profile afx" "$out" || fail "$build_kind build: format line"
done
cmp -s "$tmp/good.cmake.out" "$tmp/good.pc.out" || fail "the two builds print different things"
cat "$tmp/good.cmake.out"

echo "== both refuse $(basename "$bad") and a missing file"
run_both bad "$bad"
for build_kind in cmake pc; do
  rc_var=${build_kind}_rc
  [ "${!rc_var}" = 1 ] || fail "$build_kind build: exit ${!rc_var} on a bad stream, expected 1"
  grep -q "^decode: corrupt: " "$tmp/bad.$build_kind.err" || fail "$build_kind build: $(cat "$tmp/bad.$build_kind.err")"
  [ ! -s "$tmp/bad.$build_kind.out" ] || fail "$build_kind build printed a report for a bad stream"
done
run_both missing "$tmp/no-such.oic"
for build_kind in cmake pc; do
  rc_var=${build_kind}_rc
  [ "${!rc_var}" = 1 ] || fail "$build_kind build: exit ${!rc_var} on a missing file, expected 1"
  grep -q "^decode: i/o error: cannot open '$tmp/no-such.oic': " "$tmp/missing.$build_kind.err" ||
    fail "$build_kind build: $(cat "$tmp/missing.$build_kind.err")"
done
run_both usage
[ "$cmake_rc" = 2 ] && [ "$pc_rc" = 2 ] || fail "no argument: exit $cmake_rc / $pc_rc, expected 2"

if [ "$tools" = 1 ]; then
  echo "== the installed oicenc makes a stream with cameras, images and a TBVO; both decode it"
  "$prefix/bin/oicenc" --example torus -r 32 --image-size 24 --image-format png --tbvo -q -o "$tmp/views.oic" ||
    fail "the installed oicenc"
  run_both views "$tmp/views.oic"
  [ "$cmake_rc" = 0 ] && [ "$pc_rc" = 0 ] || fail "decoding oicenc's stream: $(cat "$tmp/views.cmake.err")"
  cmp -s "$tmp/views.cmake.out" "$tmp/views.pc.out" || fail "the two builds print different things"
  out=$tmp/views.cmake.out
  grep -qx "cameras: 6" "$out" || fail "no 'cameras: 6' in: $(cat "$out")"
  [ "$(grep -c '^image [0-5]: 24x24, PNG, alpha$' "$out")" = 6 ] || fail "image lines in: $(cat "$out")"
  grep -qx "voxel image index: yes" "$out" || fail "no voxel image index in: $(cat "$out")"
  cat "$out"
  "$prefix/bin/oicdec" --info "$tmp/views.oic" >"$tmp/info.out" || fail "the installed oicdec --info"
  tool_voxels=$(sed -n 's/^voxels: \([0-9][0-9]*\)$/\1/p' "$tmp/info.out")
  [ -n "$tool_voxels" ] || fail "no voxel count in oicdec --info: $(cat "$tmp/info.out")"
  grep -qx "voxels: $tool_voxels" "$out" || fail "oicdec --info says $tool_voxels voxels; the example: $(grep voxels "$out")"

  echo "== the installed oicenc reads a TGA texture through the installed OpenImageIO module"
  printf 'mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl t\nf 1/1 2/2 3/3 4/4\n' \
    >"$tmp/quad.obj"
  printf 'newmtl t\nKd 1 1 1\nmap_Kd tex.tga\n' >"$tmp/quad.mtl"
  # 2x1, uncompressed true colour, 24-bit, top-left origin: a red and a blue texel (BGR).
  printf '\0\0\2\0\0\0\0\0\0\0\0\0\2\0\1\0\30\40\0\0\377\377\0\0' >"$tmp/tex.tga"
  env -u OIC_OIIO_MODULE "$prefix/bin/oicenc" "$tmp/quad.obj" -r 16 --image-size 8 -q -o "$tmp/quad.oic" \
    2>"$tmp/quad.err" || fail "the installed oicenc with a TGA texture: $(cat "$tmp/quad.err")"
fi
echo "package_test: OK"
