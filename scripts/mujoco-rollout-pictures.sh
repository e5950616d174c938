#!/usr/bin/env bash
# Draws one disturbed episode per MuJoCo task for every learner of the leaderboard plan whose seed-0 cell is
# committed: MuJoCo's rendered view of the demo (left) and the learner's rollout (right) at the step after the
# disturbance, into docs/figures/mujoco/<task>-disturbance-<learner>.png, and fills the pictures block of
# docs/results-mujoco-pictures.md with them, a table per task (a row without its seed-0 cell yet shows another committed row of its learner, named, or is
# marked not run). The episode is the same for every
# learner: demo 60 (the first new_demo demo), run seed 0's first episode, so the disturbance is the same one.
# A picture is redrawn when it is missing or older than the run file behind it; --all redraws every one.
# Usage: scripts/mujoco-rollout-pictures.sh [--all] [--check]
set -euo pipefail
cd "$(dirname "$0")/.."
redraw_all=0
check=""
for a in "$@"; do
  case "$a" in
    --all) redraw_all=1 ;;
    --check) check=--check ;;
    *) echo "usage: $0 [--all] [--check]" >&2; exit 2 ;;
  esac
done
page=docs/results-mujoco-pictures.md
figures=docs/figures/mujoco
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
demo=60
# task suite scene-step (the step after the push or drop, where the recovery shows)
tasks="reacher:gymnasium:35 pusher:gymnasium:80 shelf-place:metaworld:70 peg-insert-side:metaworld:70
pick-place-hole:metaworld:70 sweep:metaworld:70"
# The plan's rows, in the page's order (the learner's name is the row's text before '+').
rows=$(python3 -c "
import json
seen = []
for c in json.load(open('results/plans/mujoco-leaderboard.plan.json'))['cells']:
    row = c['learner'] + ('+' + c['variant'] if c.get('variant') else '')
    if row not in seen: seen.append(row)
print(' '.join(seen))")
: >"$work/pictures"
for entry in $tasks; do
  IFS=: read -r task suite step <<<"$entry"
  case "$suite" in gymnasium) what="arm push" ;; *) what=$([ "$task" = sweep ] && echo "random actions" || echo drop) ;; esac
  {
    printf '### %s/disturbance (%s; step %s shown)\n\n' "$task" "$what" "$step"
    printf '| row | this episode | demo (left) and rollout (right) |\n|---|---|---|\n'
  } >>"$work/pictures"
  for row in $rows; do
    learner=${row%%+*}
    cell=results/$suite/$task/disturbance/$row/seed_0
    figure=$figures/$task-disturbance-$learner.png
    shown=$row
    if [ ! -f "$cell.json" ]; then
      # Until the plan row's seed 0 lands, another committed row of the same learner (an earlier configuration of
      # it) stands in, named as itself; its figure gives way to the plan row's once that cell is newer.
      other=$(ls -d results/$suite/$task/disturbance/"$learner"{,+*}/seed_0.json 2>/dev/null | sort | head -n 1 || true)
      if [ -z "$other" ]; then
        printf '| %s | seed 0 not run yet | |\n' "$row" >>"$work/pictures"
        continue
      fi
      cell=${other%.json}
      shown="$(basename "$(dirname "$other")"), until the row's seed 0"
    fi
    if [ -z "$check" ] && { [ "$redraw_all" = 1 ] || [ ! -f "$figure" ] || [ "$cell.json" -nt "$figure" ]; }; then
      model=()
      [ -d "$cell.model" ] && model=(--model "$cell.model")
      ./osil-bench render --suite "$suite" --setting "$task/disturbance" --demo "$demo" --learner "$learner" \
        "${model[@]}" --scene-frames "$step" --out "$work/$task-$learner.png" >&2
      mv "$work/$task-$learner-scene-$step.png" "$figure"
      echo "drew $figure" >&2
    fi
    outcome=$(python3 scripts/episode_outcome.py "$cell.json" new_demo "$demo" 0)
    printf '| %s | %s | ![%s on %s](figures/mujoco/%s) |\n' "$shown" "$outcome" "$learner" "$task" \
      "$(basename "$figure")" >>"$work/pictures"
  done
  printf '\n' >>"$work/pictures"
done
python3 scripts/fill_blocks.py scripts/mujoco-rollout-pictures.sh "$work" ${check:+"$check"} "$page:pictures"
