#!/usr/bin/env bash
# cmake --install, used the way a user outside the tree uses it: examples/cpp found through
# find_package(evogait) and again through pkg-config, built and run on the installed robots;
# the Python module imported from the installed dist-packages; every installed public header
# compiling on its own.
#   install_test.sh BUILD_DIR SOURCE_DIR [PYTHON]
set -u
build="$1" src="$2" python="${3:-}"
fail=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 ||
  { echo "FAIL install"; cat "$work/install.log"; exit 1; }
for f in lib/libevogait.a lib/cmake/evogait/evogaitConfig.cmake lib/pkgconfig/evogait.pc \
         include/evogait/eval/evaluator.hpp include/evogait/core/version.hpp bin/evogait \
         share/evogait/robots/quadruped/robot.toml; do
  [ -e "$prefix/$f" ] || { echo "FAIL install: no $f"; fail=1; }
done
# The installed robots, not the source tree's.
export EVOGAIT_DATA="$prefix/share/evogait"

cmake -S "$src/examples/cpp" -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix" \
  >"$work/configure.log" 2>&1 || { echo "FAIL find_package(evogait)"; cat "$work/configure.log"; fail=1; }
cmake --build "$work/example" >"$work/build.log" 2>&1 ||
  { echo "FAIL build examples/cpp"; cat "$work/build.log"; fail=1; }
out=$("$work/example/one_plus_one" quadruped 4 2>&1)
echo "$out" | grep -q '"evaluations": 4' || { echo "FAIL one_plus_one: $out"; fail=1; }

flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs evogait) ||
  { echo "FAIL pkg-config evogait"; fail=1; }
c++ -O0 "$src/examples/cpp/one_plus_one.cpp" -o "$work/pc" $flags 2>"$work/pc.log" ||
  { echo "FAIL build with pkg-config"; cat "$work/pc.log"; fail=1; }
out=$("$work/pc" brat 2 2>&1)
echo "$out" | grep -q '"robot": "brat"' || { echo "FAIL pkg-config build run: $out"; fail=1; }

if [ -n "$python" ]; then
  site=$(ls -d "$prefix"/lib/python3*/dist-packages 2>/dev/null | head -1)
  out=$(cd "$work" && PYTHONPATH="$site" "$python" -c \
    'import evogait; print(evogait.Evaluator(robot="brat", workers=1).space.dim)' 2>&1)
  [ "$out" -gt 0 ] 2>/dev/null || { echo "FAIL installed Python module: $out"; fail=1; }
fi

# Each public header on its own: everything it needs, it includes.
cflags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags evogait)
find "$prefix/include/evogait" -name '*.hpp' | sort >"$work/headers"
xargs -P 2 -I{} sh -c "echo '#include \"{}\"' | c++ -x c++ -fsyntax-only $cflags - 2>&1 ||
  echo 'FAIL not self-contained: {}'" <"$work/headers" >"$work/headers.log"
if grep -q FAIL "$work/headers.log"; then
  grep -B3 FAIL "$work/headers.log" | head -40
  fail=1
fi
echo "install: $(wc -l <"$work/headers") public headers checked"
[ $fail -eq 0 ] && echo "install: all passed"
exit $fail
