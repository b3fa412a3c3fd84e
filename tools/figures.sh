#!/usr/bin/env bash
# The figures of issue 30 in one command: brdfbake against the samplers a renderer would use
# instead, in the test renderer (BRDF sampling only) and without light.
#   tools/figures.sh OUTDIR [--quick] [--build DIR] [--merl FILE]...
# OUTDIR receives:
#   table2.csv        sampler,model,scene,samples,seconds,mean_rel_error — each material alone on
#                     a sphere (scene "sphere"), the three jars of the paper's §4.2 ("jars") and
#                     spheres in measured materials ("measured"); every sampler at a ladder of
#                     samples a pixel (equal samples) and for fixed wall times (equal time),
#                     against a long run of brdfbake's rejection sampler with another seed
#   error_vs_time.png error against time, log-log, a panel a scene or model, a curve a sampler
#   table3.csv        measured materials: ns a sample, weight variance, bytes a sampler holds
#   efficiency.csv    every model and sampler: Var/E² of the f·cos weight, ns, their product
#   memory.csv        file and resident bytes a material against n_max and the tree depth
#   leaves_<material>_<theta>.png, samples_<material>_<theta>.png   one slice over its disk
#   render_<scene>.png, render_<scene>.exr   spheres (every paper model), jars, measured
# --quick: small images and few samples (a few minutes; CI runs it). Without it expect about
# half an hour on two cores. --merl FILE (repeatable): measured materials from MERL files
# instead of the synthetic tables. The binaries come from DIR/bin (default: build/bin).
set -euo pipefail
usage() { echo "usage: tools/figures.sh OUTDIR [--quick] [--build DIR] [--merl FILE]..." >&2; exit 2; }
[ $# -ge 1 ] || usage
out=$1; shift
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build quick=0 merl=()
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=1 ;;
    --build) [ $# -ge 2 ] || usage; build=$(cd "$2" && pwd); shift ;;
    --merl) [ $# -ge 2 ] || usage; [ -f "$2" ] || { echo "figures.sh: no MERL file $2" >&2; exit 2; }
            merl+=("$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"); shift ;;
    *) usage ;;
  esac
  shift
done
bin=$build/bin
for t in brdfbake brdfbake_render brdfbake_disk_plot brdfbake_efficiency_benchmark brdfbake_resident_benchmark brdfbake_synthetic_merl; do
  [ -x "$bin/$t" ] || { echo "figures.sh: $bin/$t is missing: build the project first (README)" >&2; exit 2; }
done
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$out/work
rm -rf "$work" && mkdir -p "$work"
say() { echo "[figures $(date +%H:%M:%S)] $*"; }

if [ $quick = 1 ]; then
  size=40 reference=2048 ladder="4 16 64" budgets="0.02 0.08" memory_nmax="1.5 3" memory_depth="5" memory_slices=30
  sphere_materials="blinn ward cook-torrance beard-maxwell-gold"
else
  size=96 reference=16384 ladder="1 4 16 64 256" budgets="0.25 1" memory_nmax="1.3 1.5 2 3" memory_depth="4 5 6 7" memory_slices=90
  sphere_materials="ashikhmin beard-maxwell-gold blinn coupled cook-torrance he lafortune lewis phong poulin-fournier schlick-double strauss ward"
fi
samplers="rejection one-eval uniform cosine lobe-sphere lobe-hemisphere factored adaptive-cdf tabulated piecewise-linear own"

say "baking the paper's models and the measured materials"
"$bin/brdfbake" bake "$root/examples/paper_models.json" -o "$work/paper.brdfbake" > "$work/bake.log" 2>&1
measured_names=()
{
  echo '{ "defaults": { "slices": 90 }, "materials": ['
  if [ ${#merl[@]} -gt 0 ]; then
    for i in "${!merl[@]}"; do
      name=$(basename "${merl[$i]}" .binary); measured_names+=("$name")
      echo "  {\"name\": \"$name\", \"model\": \"merl\", \"file\": \"${merl[$i]}\"}$([ $i -lt $((${#merl[@]} - 1)) ] && echo ,)"
    done
  else
    for kind in glossy sheen retro; do
      "$bin/brdfbake_synthetic_merl" $kind "$work/$kind.binary"; measured_names+=("$kind")
      echo "  {\"name\": \"$kind\", \"model\": \"merl\", \"file\": \"$work/$kind.binary\"}$([ $kind != retro ] && echo ,)"
    done
  fi
  echo '] }'
} > "$work/measured.json"
"$bin/brdfbake" bake "$work/measured.json" -o "$work/measured.brdfbake" >> "$work/bake.log" 2>&1
measured_list=$(IFS=,; echo "${measured_names[*]}")

table2=$out/table2.csv
rm -f "$table2"
# compare LIBRARY SCENE_KIND SCENE_LABEL MATERIALS WIDTH HEIGHT: the reference, then every sampler.
compare() {
  local library=$1 kind=$2 label=$3 materials=$4 width=$5 height=$6 ref=$work/ref_$3_${4//,/_}.exr
  local common=(--scene "$kind" --label "$label" --materials "$materials" --width "$width" --height "$height" --quiet)
  "$bin/brdfbake_render" "$library" "${common[@]}" --sampler rejection --samples "$reference" --seed 1000 --exr "$ref" > /dev/null
  for s in $samplers; do
    local runs=()
    for n in $ladder; do runs+=("--samples $n"); done
    for t in $budgets; do runs+=("--seconds $t"); done
    for run in "${runs[@]}"; do
      # shellcheck disable=SC2086
      if ! "$bin/brdfbake_render" "$library" "${common[@]}" --sampler "$s" $run --reference "$ref" --csv "$work/rows.csv" \
             > /dev/null 2> "$work/render.err"; then
        grep -q "has no sampler of its own\|peer is for isotropic materials" "$work/render.err" && break
        cat "$work/render.err" >&2; exit 1
      fi
    done
  done
}
rm -f "$work/rows.csv"
for m in $sphere_materials; do
  say "sphere: $m"
  compare "$work/paper.brdfbake" spheres sphere "$m" "$size" "$size" > /dev/null
done
say "jars: beard-maxwell-gold, he, blinn"
compare "$work/paper.brdfbake" jars jars beard-maxwell-gold,he,blinn $((size * 3 / 2)) "$size"
say "measured: $measured_list"
compare "$work/measured.brdfbake" spheres measured "$measured_list" "$size" "$size"
cp "$work/rows.csv" "$table2"

say "pictures"
picture() {  # picture NAME LIBRARY SCENE MATERIALS WIDTH HEIGHT
  "$bin/brdfbake_render" "$work/$2.brdfbake" --scene "$3" ${4:+--materials "$4"} --width "$5" --height "$6" \
    --samples $((reference / 16)) --png "$out/render_$1.png" --exr "$out/render_$1.exr" --quiet > /dev/null
}
picture spheres paper spheres "" $((size * 4)) $((size * 4))
picture jars paper jars beard-maxwell-gold,he,blinn $((size * 6)) $((size * 4))
picture measured measured spheres "$measured_list" $((size * 4)) $((size * 4))
for spec in "paper ward 30" "paper ward 60" "paper blinn 45" "paper beard-maxwell-gold 60" "measured ${measured_names[0]} 45"; do
  read -r lib m theta <<< "$spec"
  "$bin/brdfbake_disk_plot" "$work/$lib.brdfbake" --material "$m" --theta "$theta" \
    --leaves "$out/leaves_${m}_$theta.png" --samples "$out/samples_${m}_$theta.png" > /dev/null
done

say "efficiency without light (efficiency.csv, table3.csv)"
quick_flag=(); [ $quick = 1 ] && quick_flag=(--quick)
merl_flag=(--merl synthetic); [ ${#merl[@]} -gt 0 ] && merl_flag=(--merl "${merl[0]}")
"$bin/brdfbake_efficiency_benchmark" "$root/examples/paper_models.json" "${merl_flag[@]}" "${quick_flag[@]}" \
  --csv "$out/efficiency.csv" --table3 "$out/table3.csv" > "$work/efficiency.txt"

say "memory against n_max and depth (memory.csv)"
echo "n_max,max_depth,file_bytes_per_material,resident_kib_per_material,mean_trials,ns_per_sample" > "$out/memory.csv"
for n in $memory_nmax; do
  for d in $memory_depth; do
    lib=$work/memory_${n}_$d
    echo "{ \"defaults\": { \"slices\": $memory_slices, \"max_depth\": $d, \"n_max\": $n }, \"materials\": [
      { \"name\": \"ward\", \"model\": \"ward\", \"params\": { \"rho_d\": 0.2, \"rho_s\": 0.3, \"alpha_x\": 0.15 } },
      { \"name\": \"blinn\", \"model\": \"blinn\", \"params\": { \"kd\": 0.67, \"ks\": 1, \"n\": 100 } } ] }" > "$lib.json"
    "$bin/brdfbake" bake "$lib.json" -o "$lib.brdfbake" >> "$work/bake.log" 2>&1
    "$bin/brdfbake_resident_benchmark" --file "$lib.brdfbake" --csv "$lib.csv" > /dev/null
    tail -n 1 "$lib.csv" | awk -F, -v n="$n" -v d="$d" '{ print n "," d "," $3 "," $4 "," $5 "," $6 }' >> "$out/memory.csv"
  done
done

say "plot (error_vs_time.png)"
python=python3; [ -x /usr/bin/python3 ] && python=/usr/bin/python3  # Debian's, with python3-matplotlib
"$python" "$root/tools/plot_figures.py" "$table2" "$out/error_vs_time.png"
rm -rf "$work"
say "done: $out"
