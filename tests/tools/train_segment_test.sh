#!/usr/bin/env bash
# train_segment_test.sh PATCHSEG WORKDIR: the whole product on generated
# mannequins (three poses to train on, one to test): preprocess, train a tiny
# network, check that it learns, that a resumed run ends bit-identical to an
# uninterrupted one, that segment writes every output and gives the same
# labels in one chunk or many, that evaluate scores the face labels segment
# writes, that an ensemble of models runs, that
# evaluate --model scores the test pose and --held-out a run's validation mesh,
# that a ResNet50 trains, resumes and segments, that the bundled model
# matches its record and runs by default, that a run fine-tunes a model on a
# cache made like it, and that bad inputs fail with exit 3 and no output file.
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/data/train" "$work/data/test"
fail() { echo "FAIL: $*"; exit 1; }
expect_exit() {  # CODE PATTERN ARGS...
  local code="$1" pattern="$2" status=0 output
  shift 2
  output="$("$patchseg" "$@" 2>&1)" || status=$?
  [ "$status" -eq "$code" ] || fail "exit $status, expected $code: patchseg $* -> $output"
  # A here-string, not a pipe: grep -q stops reading at the first match, and
  # under pipefail the writer's broken pipe would fail the check.
  grep -Eq -- "$pattern" <<<"$output" || fail "no /$pattern/ in: $output"
}

for seed in 1 2 3; do
  "$patchseg" mannequin -o "$work/data/train/pose$seed.obj" --labels "$work/data/train/pose$seed.txt" \
    --seed "$seed" --cell-size 0.1 > /dev/null
done
"$patchseg" mannequin -o "$work/data/test/pose9.obj" --labels "$work/data/test/pose9.txt" --seed 9 \
  --cell-size 0.1 > /dev/null
"$patchseg" preprocess --dataset "$work/data" --out "$work/cache" --m 50 > /dev/null 2>&1

train=(train --cache "$work/cache" --width 0.125 --samples-per-class 64 --schedule constant
       --lr-start 0.02 --dropout 0 --validation-fraction 0 --progress-every 1000)
"$patchseg" "${train[@]}" --out "$work/full" --epochs 4 > /dev/null 2>&1
"$patchseg" "${train[@]}" --out "$work/split" --epochs 2 > /dev/null 2>&1
"$patchseg" "${train[@]}" --out "$work/split" --epochs 4 --resume > "$work/split.out" 2>/dev/null
grep -q "no validation meshes, so the model is the latest epoch" "$work/split.out" ||
  fail "an unvalidated run reported a best validation accuracy: $(cat "$work/split.out")"
cmp "$work/full/checkpoint.psm" "$work/split/checkpoint.psm" || fail "resumed run differs from the uninterrupted one"
for f in model.psm log.csv curves.png run.json best.json; do [ -s "$work/full/$f" ] || fail "no $f"; done
# Without validation meshes model.psm is the latest epoch (0-based 3 of 4), scored by nothing.
grep -q '"epoch": 3' "$work/full/best.json" || fail "model.psm is not the last epoch: $(cat "$work/full/best.json")"
! grep -q validation_accuracy "$work/full/best.json" || fail "an unvalidated run recorded a validation accuracy"
# Learning: the last epoch's loss is below the first's, accuracy well above chance (1/8).
awk -F, 'NR == 2 { first = $4 } END { if (!($4 < first && $5 > 0.3)) { print "no learning: " first " -> " $4 ", accuracy " $5; exit 1 } }' \
  "$work/full/log.csv" || fail "the network did not learn"

model="$work/full/model.psm"
"$patchseg" segment "$work/data/test/pose9.obj" --model "$model" -o "$work/one.ply" > /dev/null 2>&1
for f in one.ply one.png one.vertex.txt one.face.txt one.confidence.txt; do [ -s "$work/$f" ] || fail "no $f"; done
"$patchseg" segment "$work/data/test/pose9.obj" --model "$work/full/checkpoint.psm" -o "$work/latest.ply" \
  --no-png > /dev/null 2>&1
cmp "$work/one.confidence.txt" "$work/latest.confidence.txt" || fail "model.psm of an unvalidated run is not its latest epoch"
"$patchseg" segment "$work/data/test/pose9.obj" --model "$model" -o "$work/many.ply" --max-grid-memory 1 \
  --no-png > "$work/many.log" 2>&1
grep -Eq '\([0-9]+ chunks' "$work/many.log" || fail "one MiB of grids did not split the mesh into chunks"
cmp "$work/one.vertex.txt" "$work/many.vertex.txt" || fail "chunked segmentation differs"
cmp "$work/one.face.txt" "$work/many.face.txt" || fail "chunked segmentation differs in its face labels"
# evaluate --model scores the face labels segment writes (the probability vote
# by default): segment's files through --pred score the same, and with
# --face-vote majority both are the paper's vote of the vertex labels.
# Their diagnostics go to a log printed on a failure (under the sanitizers it
# names a LeakSanitizer crash, which scripts/sanitize.sh then reruns).
accuracy_line() { "$patchseg" evaluate --dataset "$work/data" "$@" 2>> "$work/evaluate.log" | grep "accuracy (Eq. 5"; }
mkdir -p "$work/pred" "$work/pred_majority"
cp "$work/one.vertex.txt" "$work/pred/pose9.vertex.txt"
cp "$work/one.face.txt" "$work/pred/pose9.face.txt"
cp "$work/one.vertex.txt" "$work/pred_majority/pose9.vertex.txt"
[ "$(accuracy_line --model "$model")" = "$(accuracy_line --pred "$work/pred")" ] ||
  { cat "$work/evaluate.log" >&2; fail "evaluate --model and segment's label files through --pred score differently"; }
[ "$(accuracy_line --model "$model" --face-vote majority)" = "$(accuracy_line --pred "$work/pred_majority")" ] ||
  { cat "$work/evaluate.log" >&2; fail "--face-vote majority is not the vote of the vertex labels"; }
expect_exit 0 '"face_vote": "probability"' evaluate --dataset "$work/data" --model "$model" --json
expect_exit 0 '"face_smoothing": 0' evaluate --dataset "$work/data" --model "$model" --face-smoothing 0 --json
# Simplified: classified on 200 vertices, every vertex labelled.
"$patchseg" segment "$work/data/test/pose9.obj" --model "$model" -o "$work/coarse.ply" --max-vertices 200 \
  --no-png > "$work/coarse.log" 2>&1
grep -q "classified on a simplification to 200 vertices" "$work/coarse.log" || fail "no simplification: $(cat "$work/coarse.log")"
[ "$(wc -l < "$work/coarse.vertex.txt")" -eq "$(wc -l < "$work/one.vertex.txt")" ] || fail "simplified labels miss vertices"
expect_exit 0 "accuracy \(Eq. 5" evaluate --dataset "$work/data" --model "$model"
# The class-prior adaptation is off by default and recorded when on; a negative exponent is refused.
expect_exit 0 '"prior_exponent": 0\.0' evaluate --dataset "$work/data" --model "$model" --json
expect_exit 0 '"prior_exponent": 0\.5' evaluate --dataset "$work/data" --model "$model" --prior-exponent 0.5 --json
expect_exit 2 "prior-exponent" segment "$work/data/test/pose9.obj" --model "$model" -o "$work/never.ply" \
  --prior-exponent -1
[ ! -e "$work/never.ply" ] || fail "a refused --prior-exponent wrote output"
# An ensemble averages probabilities: a model with itself gives its own labels
# and confidences; with a model trained from another seed it runs both.
# seed7 also holds out a validation mesh: pose3, whose name hashes below 0.6 (docs/METHOD.md,
# "Validation split").
"$patchseg" train --cache "$work/cache" --width 0.125 --samples-per-class 64 --schedule constant \
  --lr-start 0.02 --dropout 0 --validation-fraction 0.6 --progress-every 1000 --out "$work/seed7" --epochs 2 \
  --seed 7 > /dev/null 2>&1
"$patchseg" segment "$work/data/test/pose9.obj" --model "$model" --model "$model" -o "$work/twice.ply" \
  --no-png > /dev/null 2>&1
cmp "$work/one.vertex.txt" "$work/twice.vertex.txt" || fail "a model averaged with itself changed the labels"
cmp "$work/one.confidence.txt" "$work/twice.confidence.txt" || fail "a model averaged with itself changed the confidences"
expect_exit 0 "models .*full/model.psm .*seed7/model.psm" segment "$work/data/test/pose9.obj" --model "$model" \
  --model "$work/seed7/model.psm" -o "$work/pair.ply" --no-png
expect_exit 0 "accuracy \(Eq. 5" evaluate --dataset "$work/data" --model "$model" --model "$work/seed7/model.psm"
expect_exit 0 "accuracy \(Eq. 5" evaluate --dataset "$work/data" --model "$model" --max-vertices 200
# --held-out scores the run's validation meshes only.
expect_exit 0 "mean \(1 meshes\)" evaluate --dataset "$work/data" --model "$model" --held-out "$work/seed7"
held_out="$("$patchseg" evaluate --dataset "$work/data" --model "$model" --held-out "$work/seed7" 2> /dev/null)"
grep -q "^pose3 " <<<"$held_out" || fail "evaluate --held-out did not score pose3"
expect_exit 3 "full/run.json: the run held out no validation mesh" evaluate --dataset "$work/data" \
  --model "$model" --held-out "$work/full"

# Fine-tuning: preprocess --like remakes the model's cache byte for byte, and
# train --init starts from its weights (the first epoch's loss already below
# the last of the run that made it, where a fresh start repeats that run's
# first epoch), recorded so a resume continues it bit-identically.
"$patchseg" preprocess --dataset "$work/data" --out "$work/cache_like" --like "$model" > /dev/null 2>&1
for entry in "$work"/cache/*/*.psc; do
  cmp "$entry" "$work/cache_like/${entry#"$work/cache/"}" || fail "preprocess --like differs in $entry"
done
expect_exit 2 "--m excludes --like" preprocess --dataset "$work/data" --out "$work/none" --like "$model" --m 40
"$patchseg" "${train[@]}" --out "$work/tuned" --epochs 2 --init "$model" > /dev/null 2>&1
awk -F, 'NR == FNR { last = $4; next }
  FNR == 2 && !($4 < last) { print "fine-tuning started at loss " $4 ", its model ended at " last; exit 1 }' \
  "$work/full/log.csv" "$work/tuned/log.csv" || fail "train --init did not start from the model"
"$patchseg" "${train[@]}" --out "$work/tuned_split" --epochs 1 --init "$model" > /dev/null 2>&1
"$patchseg" train --out "$work/tuned_split" --epochs 2 --resume > /dev/null 2>&1
cmp "$work/tuned/checkpoint.psm" "$work/tuned_split/checkpoint.psm" || fail "a resumed fine-tuning run differs"
expect_exit 3 "full/model.psm: the model has width 0.125, --width 0.25 was given" train --cache "$work/cache" \
  --out "$work/none" --epochs 1 --init "$model" --width 0.25

# ResNet50 (--arch): recorded in run.json and the checkpoint, from which a
# resume, segment and evaluate take the network; --init refuses another --arch.
"$patchseg" train --cache "$work/cache" --arch resnet50 --width 0.125 --samples-per-class 8 --dropout 0 \
  --validation-fraction 0 --out "$work/resnet" --epochs 1 > /dev/null 2>&1
grep -q '"model": "resnet50 width 0.125' "$work/resnet/run.json" || fail "run.json does not name the resnet50"
expect_exit 0 "trained 2 epochs" train --out "$work/resnet" --epochs 2 --resume
expect_exit 0 "wrote .*resnet.ply" segment "$work/data/test/pose9.obj" --model "$work/resnet/model.psm" \
  -o "$work/resnet.ply" --max-vertices 200 --no-png
expect_exit 0 "accuracy \(Eq. 5" evaluate --dataset "$work/data" --model "$work/resnet/model.psm" --max-vertices 200
expect_exit 3 "resnet/model.psm: the model is a resnet50, --arch vgg16 was given" train --cache "$work/cache" \
  --out "$work/none" --epochs 1 --init "$work/resnet/model.psm" --arch vgg16

# The bundled model is the one its record describes, and segments without --model.
models="$(dirname "$0")/../../models"
recorded="$(grep -o '"sha256": "[0-9a-f]*"' "$models/default.json" | cut -d'"' -f4)"
[ "$(sha256sum "$models/default.psm" | cut -d' ' -f1)" = "$recorded" ] || fail "models/default.psm does not match models/default.json"
expect_exit 0 "segmented .*model .*default.psm" segment "$work/data/test/pose9.obj" -o "$work/default.ply" --no-png

# Bad input: exit 3 naming the file, nothing written.
expect_exit 3 "a run is already here" "${train[@]}" --out "$work/full" --epochs 4
expect_exit 3 "cannot resume: .*seed" "${train[@]}" --out "$work/full" --epochs 5 --seed 7 --resume
expect_exit 3 "nothing to resume" "${train[@]}" --out "$work/none" --epochs 1 --resume
expect_exit 3 "nothing to resume" train --out "$work/none" --resume
expect_exit 2 "--cache is required" train --out "$work/none"
# Resumed from the folder alone: the options, paths with spaces and quotes included, come from run.json.
cp -r "$work/cache" "$work/odd 'cache'"
"$patchseg" train --cache "$work/odd 'cache'" --out "$work/odd run" --width 0.125 --samples-per-class 8 \
  --epochs 1 --validation-fraction 0 > /dev/null 2>&1
expect_exit 0 "trained 2 epochs" train --out "$work/odd run" --epochs 2 --resume
# A run.json of an earlier release holds no options record: given again, the options resume the run,
# and one that differs from the checkpoint's is refused.
python3 - "$work/odd run/run.json" <<'PY'
import json, sys
record = json.load(open(sys.argv[1]))
del record["options"]
json.dump(record, open(sys.argv[1], "w"))
PY
expect_exit 3 "cannot resume" train --cache "$work/odd 'cache'" --out "$work/odd run" --width 0.125 \
  --samples-per-class 8 --epochs 3 --validation-fraction 0 --seed 9 --resume
expect_exit 0 "trained 3 epochs" train --cache "$work/odd 'cache'" --out "$work/odd run" --width 0.125 \
  --samples-per-class 8 --epochs 3 --validation-fraction 0 --resume
expect_exit 3 "no_cache/train" train --cache "$work/no_cache" --out "$work/none"
# Pooled caches: the same options train on both; other options are refused.
"$patchseg" preprocess --dataset "$work/data" --out "$work/cache_m40" --m 40 > /dev/null 2>&1
expect_exit 3 "cache_m40: made with other preprocess options" "${train[@]}" --cache "$work/cache_m40" \
  --out "$work/none" --epochs 1
expect_exit 3 "cache_m40: made with other preprocess options than .*full/model.psm was trained on" \
  train --cache "$work/cache_m40" --out "$work/none" --epochs 1 --init "$model"
cp -r "$work/cache" "$work/cache_copy"
"$patchseg" "${train[@]}" --cache "$work/cache_copy" --out "$work/pooled" --epochs 1 > "$work/pooled.log" 2>&1
grep -q "6 training meshes" "$work/pooled.log" || fail "pooled caches: $(cat "$work/pooled.log")"
grep -q -- "--cache $work/cache --cache $work/cache_copy" "$work/pooled/run.json" || fail "run.json lacks both caches"
head -c 1000 "$model" > "$work/truncated.psm"
expect_exit 3 "truncated.psm" segment "$work/data/test/pose9.obj" --model "$work/truncated.psm" -o "$work/bad.ply"
expect_exit 3 "truncated.psm" segment "$work/data/test/pose9.obj" --model "$model" --model "$work/truncated.psm" \
  -o "$work/bad.ply"
expect_exit 3 "nan_coordinate.obj" segment "$(dirname "$0")/../data/mesh/nan_coordinate.obj" --model "$model" -o "$work/bad.ply"
expect_exit 3 "no such model" segment "$work/data/test/pose9.obj" --model "$work/missing.psm" -o "$work/bad.ply"
[ ! -e "$work/bad.ply" ] || fail "a failed segment left bad.ply"
echo "train/segment end to end: pass"
