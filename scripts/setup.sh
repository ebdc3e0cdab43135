#!/usr/bin/env bash
# glint's one set-up script, behind the README's two commands:
#   scripts/setup.sh demo   install what is missing, build (Release), render the built-in scene
#   scripts/setup.sh test   install what is missing, build, run the whole test suite through CTest
# Works on a fresh Debian 12 as root, or as a user with sudo. BUILD_DIR overrides the build folder.
set -euo pipefail

mode=${1:-demo}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$here/build}

packages=(
  build-essential cmake ninja-build pkg-config git
  libegl-dev libgl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libosmesa6 libosmesa6-dev
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libopenimageio-dev openimageio-tools libpng-dev zlib1g-dev libjpeg-dev libwebp-dev libopenexr-dev
  libdraco-dev libmeshoptimizer-dev  # glTF's KHR_draco_mesh_compression and EXT_meshopt_compression
  libcli11-dev libfmt-dev libgtest-dev googletest libbenchmark-dev
  python3-numpy python3-matplotlib clang-format clang-tidy
  parallel slurm-wlm munge  # the sharding tests: GNU parallel, and a Slurm cluster the test starts itself
  clang libclang-rt-14-dev libfuzzer-14-dev  # the libFuzzer targets (tests/fuzz): clang's sanitizer and fuzzer runtimes
)

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "glint setup: installing ${missing[*]}"
  as_root=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "glint setup: run as root or install sudo" >&2; exit 1; }
    as_root=(sudo)
  fi
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Each stage of the test says how long it took (issue 29 §8: what CI costs, stage by stage, on the machine it ran on).
stage_started=0  # from the start of the script: the packages too
stage_done() {
  echo "glint setup: stage '$1' took $((SECONDS - stage_started)) s"
  stage_started=$SECONDS
}

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DGLINT_WERROR=ON \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null

case "$mode" in
  # The demo builds only what it runs: glint and its OpenImageIO module, none of the tests.
  demo) cmake --build "$build" --parallel "$(nproc)" --target glint ;;
  *)
    cmake --build "$build" --parallel "$(nproc)"
    stage_done "packages, configure and build"
    ;;
esac

case "$mode" in
  demo)
    "$build/glint" render -o "$here/glint.png"
    echo "glint setup: rendered the built-in crates scene to $here/glint.png"
    ;;
  test)
    # The Khronos glTF-Validator for the generated glTF fixtures (tests/gltf/validate_fixtures.mjs), from npm
    # into the build tree, pinned (npm has only pre-releases of 2.0). Without Node.js, or offline, that one
    # test is skipped and says why.
    validator=$build/tools/gltf-validator
    validator_version=2.0.0-dev.3.10
    if ! command -v npm >/dev/null; then
      echo "glint setup: npm not found, the glTF-Validator test will be skipped (apt-get install nodejs npm)"
    elif ! grep -qs "\"version\": \"$validator_version\"" "$validator/node_modules/gltf-validator/package.json"; then
      npm install --prefix "$validator" --no-audit --no-fund --loglevel=error "gltf-validator@$validator_version" >/dev/null ||
        echo "glint setup: could not install gltf-validator, the glTF-Validator test will be skipped" >&2
    fi
    # glTF-Transform, which re-encodes the shared sample models with Draco, meshopt, quantization and WebP for
    # tests/tools/compressed_variants_test.sh; pinned, into the build tree. Without it that test is skipped.
    transform=$build/tools/gltf-transform
    transform_version=4.5.1
    if command -v npm >/dev/null &&
      ! grep -qs "\"version\": \"$transform_version\"" "$transform/node_modules/@gltf-transform/cli/package.json"; then
      npm install --prefix "$transform" --no-audit --no-fund --loglevel=error "@gltf-transform/cli@$transform_version" \
        >/dev/null || echo "glint setup: could not install @gltf-transform/cli, its test will be skipped" >&2
    fi
    stage_done "npm tools"
    # clang-tidy (.clang-tidy) on the code changed since the commit .ci/tidy-verified names, the last whose whole
    # tree passed it (a whole run takes ~7 minutes on two cores); everything when that commit is not in this
    # history. clang-format is checked by CTest (style.clang_format), over every file.
    verified=$(tr -d '[:space:]' <"$here/.ci/tidy-verified" 2>/dev/null || true)
    if [[ -n $verified ]] && git -C "$here" rev-parse --verify --quiet "$verified^{commit}" >/dev/null; then
      bash "$here/scripts/check-style.sh" --tidy-only --changed "$verified" "$build"
    else
      bash "$here/scripts/check-style.sh" --tidy-only "$build"
    fi
    stage_done clang-tidy
    # JUnit XML of every test for CI systems to show (each golden case also writes its own through glint compare
    # --junit, in build/tests/golden/junit/).
    (cd "$build" && ctest --output-on-failure --parallel "$(nproc)" --timeout 600 --output-junit "$build/ctest-junit.xml")
    stage_done ctest
    # One clang tree for the sanitizers and the fuzzers, with OSS-Fuzz's flags (-O1, line tables, assertions on):
    # the wings a stranger's bytes reach (base, image, loaders, compare) and the glTF tests again under
    # AddressSanitizer and UndefinedBehaviorSanitizer, on every malformed input (unit tests, the shared invalid glTF
    # files, corruptions, the generated fixtures), and the libFuzzer targets (tests/fuzz), each fuzzing a bounded
    # number of executions from its seeds and replaying every input once kept in tests/fuzz/regressions
    # (-DGLINT_FUZZ_SECONDS=N fuzzes N seconds instead). Only the libraries those tests link are built, once for
    # both; the glTF fixtures are the release tree's. Mesa's own allocations are not glint's: no leak check in
    # the unit tests (the fuzzers check leaks).
    sanitized=${SANITIZE_BUILD_DIR:-$build-sanitize}
    seeds=()
    [[ -d $here/../shared/assets ]] && seeds=(-DGLINT_FUZZ_SEEDS="$here/../shared/assets")
    cmake -S "$here" -B "$sanitized" "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug \
      -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DCMAKE_C_FLAGS_DEBUG="-O1 -gline-tables-only" \
      -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DGLINT_FUZZ=ON -DGLINT_BUILD_BENCHMARKS=OFF \
      -DGLINT_GLTF_FIXTURES_FROM="$build/gltf-fixtures" "${seeds[@]}" >/dev/null
    cmake --build "$sanitized" --parallel "$(nproc)" --target glint_unit_base_tests glint_unit_image_tests \
      glint_unit_loaders_tests glint_unit_compare_tests glint_gltf_tests glint_fuzzers
    # The other wings' tests are not built here (CTest lists them as NOT_BUILT); the validator test is the release
    # tree's.
    (cd "$sanitized" && ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --output-on-failure --parallel "$(nproc)" --timeout 600 -L 'unit|gltf|fuzz' \
        -E 'NOT_BUILT|fixtures_pass_gltf_validator')
    stage_done "sanitizers and fuzzers"
    ;;
  *)
    echo "usage: scripts/setup.sh demo|test" >&2
    exit 2
    ;;
esac
