#!/usr/bin/env bash
# Screening at scale on a Slurm cluster: one array task per study of the manifest, each running
# `idv batch --study N` on its node; a last job (after the array) writes OUT/results.jsonl.
#
#   n=$(grep -cv '^[[:space:]]*\(#\|$\)' studies.txt)
#   jid=$(sbatch --parsable --array=1-"$n" deploy/slurm/screen-array.sh studies.txt /shared/screening)
#   sbatch --dependency=afterany:"$jid" --wrap "idv batch studies.txt --out /shared/screening --no-view"
#
# OUT must be on a file system every node sees; the manifest's folders too (or pacs: lines and
# IDV_PACS=AET@HOST:PORT in the environment). A task that fails is retried by submitting the
# array again: finished studies are skipped.
#SBATCH --job-name=idv-screen
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=00:30:00
#SBATCH --output=idv-screen-%A_%a.log
set -euo pipefail
manifest=${1:?usage: screen-array.sh MANIFEST OUT}
out=${2:?usage: screen-array.sh MANIFEST OUT}
task=${SLURM_ARRAY_TASK_ID:?run as a Slurm array job (sbatch --array=1-N)}
pacs=()
if [ -n "${IDV_PACS:-}" ]; then pacs=(--pacs "$IDV_PACS"); fi
exec "${IDV:-idv}" batch "$manifest" --out "$out" --study "$task" --no-view "${pacs[@]}"
