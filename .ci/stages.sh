# Stage timing for the CI scripts (sourced by .ci/test and .ci/hardening; not run on its own).
#   stages_begin PREFIX   start the clock; PREFIX starts every line printed
#   stage NAME            the stage since the last call is done: prints
#                         "PREFIX: NAME done in N s (CPU M s)", the CPU time (user + sys) of the
#                         processes the stage ran, and appends "N NAME" to $REMORA_CI_STAGES
#                         when it is set (.ci/run names the slowest stage from it)
#   stages_end            prints "PREFIX: all stages passed in N s"
# The CPU time is that of the finished child processes of this shell: the cutime and cstime
# fields of /proc/<this shell>/stat, in clock ticks.
_stage_ticks=$(getconf CLK_TCK)
_stage_children_cpu_ms() {
  local stat
  read -r stat </proc/$$/stat
  stat=${stat##*) }
  # shellcheck disable=SC2086
  set -- $stat
  echo $(((${14} + ${15}) * 1000 / _stage_ticks))
}
stages_begin() {
  _stage_prefix="$1"
  _stage_begin=$SECONDS
  _stage_start=$SECONDS
  _stage_cpu=$(_stage_children_cpu_ms)
}
stage() {
  local cpu wall
  cpu=$(_stage_children_cpu_ms)
  wall=$((SECONDS - _stage_start))
  echo "$_stage_prefix: $1 done in $wall s (CPU $(((cpu - _stage_cpu) / 1000)) s)"
  if [ -n "${REMORA_CI_STAGES:-}" ]; then echo "$wall $1" >>"$REMORA_CI_STAGES"; fi
  _stage_start=$SECONDS
  _stage_cpu=$cpu
}
stages_end() {
  echo "$_stage_prefix: all stages passed in $((SECONDS - _stage_begin)) s"
}
