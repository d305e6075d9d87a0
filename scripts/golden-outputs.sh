#!/usr/bin/env bash
# Writes a fixed set of outputs of the tool (every family generated, solved on every path and
# format, classified, verified, plotted) to compare two builds byte for byte:
#   bash scripts/golden-outputs.sh OLD/alhazen out-old; bash scripts/golden-outputs.sh NEW/alhazen out-new
#   diff -r out-old out-new      # empty when the behaviour is unchanged (used for the restructuring)
# Compare two runs with: diff -r OUT_BEFORE OUT_AFTER   (must print nothing)
set -u
A=$(realpath "$1"); O=$2; mkdir -p "$O"; cd "$O"
"$A" generate --count 40 --seed 3 --threads 2 --output ds.jsonl >/dev/null 2>&1; rm -f ds.jsonl.manifest.json
"$A" generate --count 40 --seed 3 --format csv --output ds.csv >/dev/null 2>&1; rm -f ds.csv.manifest.json
python3 - <<'PY'
import json
with open("ds.jsonl") as f, open("in.txt","w") as o:
    for line in f:
        r=json.loads(line); v=r["s"]+r["l"]+r.get("center",["0x0p+0"]*3)+[r.get("radius","0x1p+0")]
        o.write(" ".join(v)+"\n")
PY
for p in certified exact fast; do
  "$A" solve in.txt --path $p --threads 2 > solve_$p.jsonl 2>solve_$p.err; echo $? >> solve_$p.err
  "$A" solve in.txt --path $p --format csv --threads 1 > solve_$p.csv 2>/dev/null
done
"$A" solve in.txt --bits 1000 --threads 2 > solve_bits1000.jsonl 2>/dev/null
"$A" solve in.txt --algebraic --path exact --threads 2 > solve_alg.jsonl 2>/dev/null
"$A" classify in.txt > classify.jsonl 2>/dev/null
"$A" solve --example > example.jsonl 2>/dev/null
"$A" classify --example --format csv > example_classify.csv 2>/dev/null
for i in fast seed exact; do
  "$A" verify ds.jsonl --implementation $i --threads 2 > verify_$i.txt 2>&1; echo $? >> verify_$i.txt
done
"$A" plot query --S -2,1,0 --L 1,1,1 > pole.svg 2>/dev/null
"$A" plot map --L 3,0,0 --implementation seed --threads 2 > map.svg 2>/dev/null
ls | wc -l
