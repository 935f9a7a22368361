#!/usr/bin/env bash
# The runs whose replay pages the browser test opens (tests/view/CMakeLists.txt): one per command
# that writes a page, on four models: the Section 6 planar ACROBOTER (simulate), the spatial
# rectangle (simulate), a quadrotor with a slung load (simulate and inverse), the mass-spring chain
# (simulate: springs) and the planar ACROBOTER held by its equilibrium inputs (simulate-open,
# its model read from a folder with "</script>" in its name).
# Usage: make_runs.sh UNDERACT_CLI EXAMPLES_DIR OUT_DIR
set -euo pipefail
cli=$1 ex=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
export UNDERACT_NO_PLOTS=1
"$cli" simulate "$ex/acroboter_planar.yaml" -o "$out/planar" >/dev/null
"$cli" simulate "$ex/acroboter_spatial_rectangle.yaml" -o "$out/rectangle" >/dev/null
"$cli" simulate "$ex/quadrotor_slung_load.yaml" -o "$out/quadrotor" >/dev/null
"$cli" inverse "$ex/quadrotor_slung_load.yaml" -o "$out/quadrotor_inverse" >/dev/null
"$cli" simulate "$ex/mass_spring_chain.yaml" -o "$out/chain" >/dev/null
# the model from a folder whose name would end the page's script element if carried raw (the
# scene holds the model's path): the page must still load
odd="$out/odd</script><!--folder"
mkdir -p "$odd"
cp "$ex/acroboter_planar.yaml" "$odd/"
"$cli" equilibrium "$odd/acroboter_planar.yaml" -o "$out/hold.csv" --t-end 1 >/dev/null
"$cli" simulate-open "$odd/acroboter_planar.yaml" --inputs "$out/hold.csv" -o "$out/open" >/dev/null
grep -q 'odd</script><!--folder' "$out/open/scene.json"
! grep -q 'odd</script' "$out/open/view.html"
for d in planar rectangle quadrotor quadrotor_inverse chain open; do
  test -s "$out/$d/view.html" || { echo "no view.html in $out/$d" >&2; exit 1; }
done
echo "pages in $out"
