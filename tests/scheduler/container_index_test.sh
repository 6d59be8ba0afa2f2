#!/usr/bin/env bash
# The Kubernetes Indexed Job and the AWS Batch array job of examples/schedulers, run the way the
# cluster would: their exact container command once per index, with the variables that index
# gets (JOB_COMPLETION_INDEX, AWS_BATCH_JOB_ARRAY_INDEX, and the environment the file sets),
# /data being a temporary folder. The shards must merge (each frame exactly once) into what one
# process running the command without --shard writes, byte for byte.
#   tests/scheduler/container_index_test.sh SKINBAKE_BINARY SOURCE_DIR
BIN=$1 SRC=$2
source "$(dirname "$0")/common.sh"
EXAMPLES=$SRC/examples/schedulers
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT

# Prints, one per line: the count of indices, KEY=VALUE environment entries, then "--" and the
# skinbake arguments, from the example file $1.
describe() {
  python3 - "$1" "$EXAMPLES" <<'PY'
import json, re, sys
path, folder = sys.argv[1], sys.argv[2]
if path.endswith(".yaml"):
    text = open(path).read()
    # The manifest keeps command and values in YAML's JSON-compatible flow style.
    count = int(re.search(r"^\s*completions:\s*(\d+)", text, re.M).group(1))
    parallel = int(re.search(r"^\s*parallelism:\s*(\d+)", text, re.M).group(1))
    assert re.search(r"^\s*completionMode:\s*Indexed\s*$", text, re.M), "not an Indexed Job"
    command = json.loads(re.search(r"^\s*command:\s*(\[.*\])\s*$", text, re.M).group(1))
    assert command[0] == "skinbake", command
    args = command[1:]
    env = dict(re.findall(r'- name:\s*(\w+)\s*\n\s*value:\s*"([^"]*)"', text))
else:
    job = json.load(open(path))
    submit = json.load(open(folder + "/aws-batch-submit-job.json"))
    assert submit["jobDefinition"] == job["jobDefinitionName"]
    count = submit["arrayProperties"]["size"]
    args = job["containerProperties"]["command"]  # the image's ENTRYPOINT is skinbake
    env = {e["name"]: e["value"] for e in job["containerProperties"]["environment"]}
print(count)
for k, v in env.items(): print(f"{k}={v}")
print("--")
for a in args: print(a)
PY
}

run_example() {  # FILE INDEX_VARIABLE
  local file=$1 variable=$2 name
  name=$(basename "$file")
  mapfile -t lines < <(describe "$file")
  local count=${lines[0]} data=$D/$name/data env=() args=() single=() i seen_dashes=0
  for line in "${lines[@]:1}"; do
    if [ "$line" = -- ]; then seen_dashes=1; continue; fi
    if [ $seen_dashes = 0 ]; then env+=("$line"); else args+=("${line//\/data/$data}"); fi
  done
  [ " ${env[*]} " = " SKINBAKE_SHARD_COUNT=$count " ] ||
    fail "$name: SKINBAKE_SHARD_COUNT must equal the $count indices (env: ${env[*]})"
  mkdir -p "$data"
  ln -s "$TUBE" "$data/character.gltf"
  for ((i = 0; i < count; i++)); do
    env "${env[@]}" "$variable=$i" "$BIN" "${args[@]}"
  done
  # The output is the command's second path; merge as the examples say: a frame folder from
  # itself, a cache from the folder it is in.
  local output=${args[2]} parts=${args[2]}
  case $output in *.pc2 | *.mdd | *.npy | *.obj) parts=$(dirname "$output") ;; esac
  "$BIN" merge "$output" "$parts"
  mv "$data/out" "$D/$name/sharded"
  # The same command in one process (no --shard), into the same paths.
  for ((i = 0; i < ${#args[@]}; i++)); do
    case ${args[i]} in
      --shard) i=$((i + 1)) ;;
      *) single+=("${args[i]}") ;;
    esac
  done
  "$BIN" "${single[@]}"
  same_outputs "$D/$name/sharded" "$data/out"
}

run_example "$EXAMPLES/kubernetes-indexed-job.yaml" JOB_COMPLETION_INDEX
run_example "$EXAMPLES/aws-batch-job-definition.json" AWS_BATCH_JOB_ARRAY_INDEX
