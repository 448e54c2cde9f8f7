#!/usr/bin/env bash
# Mutation check of the framework tests: breaks one formula of src/core at a
# time in a scratch copy of the tree and reports how many core tests fail.
# Every line must report at least one failing test. Takes a few minutes;
# it checks the committed tree (HEAD).
set -u
root="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
src=$work/src; bld=$work/build; pristine=$work/pristine
mkdir -p $src $pristine
# The committed tree, so that work in progress elsewhere cannot break it.
(cd "$root" && git archive HEAD CMakeLists.txt src/core tests/CMakeLists.txt tests/core tests/layers) | tar -x -C $pristine
cp -a $pristine/. $src/
cmake -S $src -B $bld -G Ninja -DVOLFOCUS_BUILD_BENCH=OFF >/dev/null
ninja -C $bld -j2 CoreTest >/dev/null || { echo "baseline build failed"; exit 1; }
run() { # name file from to
  cp $pristine/$2 $src/$2
  python3 - "$src/$2" "$3" "$4" <<'PY'
import sys
p,a,b=sys.argv[1:]
s=open(p).read()
assert a in s, "pattern not found: "+a
open(p,'w').write(s.replace(a,b,1))
PY
  ninja -C $bld -j2 CoreTest >/dev/null 2>&1 || { echo "$1: build failed"; cp $pristine/$2 $src/$2; return; }
  fails=$($bld/tests/core/CoreTest 2>/dev/null | grep -c '^\[  FAILED  \].*\.' )
  echo "$1: $fails failing tests"
  cp $pristine/$2 $src/$2
}
run "bifocal context clamp removed" src/core/AxisMapping.cpp "const double limit = (room - reserved) / half;" "const double limit = 1e9 + 0 * (room - reserved) / half;"
run "fisheye (1+d) -> (1+2d)" src/core/AxisMapping.cpp "return den > Real(0) ? xf * x * (Real(1) + d) / den : x;" "return den > Real(0) ? xf * x * (Real(1) + d + d) / den : x;"
run "lens ring width zero allowed" src/core/AxisMapping.cpp "p.lensTransition <= 0.0 ||" "p.lensTransition < 0.0 ||"
run "lens weight not squared" src/core/AxisMapping.cpp "    return w * w;" "    return w;"
run "eq 5.3 dist not subtracted" src/core/Attenuation.cpp "return std::clamp((fromEdge - a * edgeToFocus) / span, Real(0), Real(1));" "return std::clamp((fromEdge) / span, Real(0), Real(1));"
run "eq 5.4 wrong side" src/core/Attenuation.cpp "const bool facesViewer = low ? gaze < Real(0) : gaze > Real(0);" "const bool facesViewer = low ? gaze > Real(0) : gaze < Real(0);"
run "highlight half-distance 2 -> 1" src/core/Highlighting.cpp "Real(1) - Real(2) * std::abs(centre - x)" "Real(1) - Real(1) * std::abs(centre - x)"
run "eq 5.5 as linear blend" src/core/Highlighting.cpp "return glm::max(v - (glm::dvec3(1.0) - h) * std::clamp(amount, 0.0, 1.0), glm::dvec3(0.0));" "return glm::mix(v, h, std::clamp(amount, 0.0, 1.0));"
run "6.8 mask of own axis used" src/core/FocusContext.cpp "const glm::vec<3, Real> disp(t[0].offset * t[1].mask * t[2].mask," "const glm::vec<3, Real> disp(t[0].offset * t[0].mask * t[2].mask,"
run "LUT texel-centre remap dropped" src/core/EffectLut.cpp "return (displayed * (size - 1) + 0.5) / size;" "return displayed + 0 * size;"
run "half rounding truncates" src/core/Half.cpp "if (remainder > 0x1000u || (remainder == 0x1000u && (h & 1u))) ++h;" "if (remainder > 0x1fffu) ++h;"
run "DICOM ramp uses thesis half-width" src/core/TransferFunction.cpp "/ (w - 1.0) + 0.5" "/ (2.0 * w) + 0.5"
