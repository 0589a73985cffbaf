#!/usr/bin/env bash
# Issue 29: every folder famvr writes passes `famvr rerun`. Runs each command of studies/commands/
# once (small settings) into a folder, then `famvr rerun` on it; prints "command -> exit code of the
# run, exit code of the rerun, matches". Not part of ctest (about a minute); the note lists its output.
# Usage: tests/probe/rerun_every_command.sh BUILD_DIR [WORK_DIR]
set -u
BUILD=$(cd "${1:?build folder}" && pwd)
F="$BUILD/famvr"
SRC=$(cd "$(dirname "$0")/../.." && pwd)
W=${2:-$(mktemp -d "${TMPDIR:-/tmp}/famvr_rerun_all.XXXXXX")}
mkdir -p "$W" && cd "$W" || exit 1
D=$SRC/data; S=$SRC/studies-data
shrink() {  # shrink FILE OUT PYTHON-EXPRESSIONS-ON-j
  python3 - "$1" "$2" "$3" "$SRC" <<'PY'
import json, sys, os
src, out, expr, root = sys.argv[1:5]
j = json.load(open(src))
def fix(o):  # study-relative paths -> absolute
    for k in ("actuator", "arm", "controller_actuator"):
        if isinstance(o.get(k), str) and not os.path.isabs(o[k]):
            o[k] = os.path.normpath(os.path.join(os.path.dirname(src), o[k]))
fix(j)
for r in j.get("runs", []): fix(r)
exec(expr)
json.dump(j, open(out, "w"))
PY
}
shrink $S/fig10.json sim.json 'j["runs"]=j["runs"][:2]; j["trajectory"]["duration_s"]=0.5'
shrink $S/fig10.json sweep.json 'j.pop("runs",None); j["space"]={"grid":[{"field":"trajectory.duration_s","values":[0.3,0.5]}]}; j["scheme"]="batch"'
shrink $S/tune_gains.json tune.json 'j["tune"]["starts"]=1; j["tune"]["max_evaluations"]=4; j["trajectory"]["duration_s"]=0.5; j["trajectory"]["hold_after_s"]=0.2'
shrink $S/tune_csf.json tcsf.json 'j["tune_csf"]["s_eps"]=[0.9,1.0]; j["tune_csf"]["tolerance"]=0.05; j["tune_csf"]["trajectories"]={"grid":[{"field":"trajectory.duration_s","values":[1]}]}'
shrink $S/robust_csf.json rcsf.json 'j["robust_csf"]["draws"]=4; j["robust_csf"]["c_SF"]["count"]=2; j["robust_csf"]["trajectories"]={"grid":[{"field":"trajectory.duration_s","values":[1]}]}'
shrink $S/anti_chatter.json ac.json 'a=j["anti_chatter"]; a["s_eps"]=[0.9]; a["schemes"]=["batch"]; a["rules"]=a["rules"][:1]; a["rules"][0]["tolerance"]=0.1; j["trajectory"]["duration_s"]=1; j["trajectory"]["hold_after_s"]=0.2'
shrink $S/gsa_lift.json gsa.json 'j["gsa"]["N"]=8; j["gsa"]["bootstrap"]=20; j["trajectory"]["duration_s"]=0.5; j["trajectory"]["hold_after_s"]=0.2; j.pop("runs",None)'
echo '{"units": [{"actuator": "'$D'/latex_fam.json", "count": 2}, {"actuator": "'$D'/latex_fam_small.json", "count": 1}], "order": "size"}' > bundle.json
"$F" simulate --study $S/identify_truth.json --run lift --out rec_src --record "$W/rec.csv" >/dev/null 2>&1 || true
run() {  # run NAME OUTPUT-FOR-RERUN COMMAND...
  local name=$1 target=$2; shift 2
  "$F" "$@" >"$name.out" 2>"$name.err"; local rc=$?
  local rr=- m=-
  if [ $rc -eq 0 ]; then
    "$F" rerun "$target" >"$name.rerun.out" 2>"$name.rerun.err"; rr=$?
    m=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1])).get('matches'))" "$name.rerun.out" 2>/dev/null || echo "?")
  fi
  printf '%-28s run %s  rerun %s  matches %s  %s\n' "$name" "$rc" "$rr" "$m" "$(tail -c 160 "$name.err" | tr '\n' ' ' | cut -c1-120)"
}
run actuator            -           actuator --pressure-kPa 300 --strain 0.05
run simulate            o_sim       simulate --study sim.json --out o_sim
run sweep               o_sweep     sweep --threads 1 --study sweep.json --out o_sweep
run control-map         o_cm        control-map --points 21 --bundle bundle.json --out o_cm
run transition-map      o_tm        transition-map --out o_tm
run force-strain        o_fs        force-strain --strain-points 7 --out o_fs
run sensitivity-grid    o_sens      sensitivity --grid --pressure-points 3 --strain-points 3 --out o_sens
run fit                 o_fit/fit.json fit --data $D/latex_characterization.csv --out o_fit/fit.json
run synthesize          o_syn/c.csv synthesize-characterization --out o_syn/c.csv
run transition-risk     o_tr        transition-risk --draws 20 --strain-points 3 --threads 1 --fit o_fit/fit.json --out o_tr
run tune                o_tune      tune --threads 1 --study tune.json --out o_tune
run tune-csf            o_tcsf      tune-csf --threads 1 --study tcsf.json --out o_tcsf
run robust-csf          o_rcsf      robust-csf --threads 1 --study rcsf.json --fit o_fit/fit.json --out o_rcsf
run anti-chatter        o_ac        anti-chatter --threads 1 --study ac.json --out o_ac
run plan-characterization o_plan    plan-characterization --points 6 --noise-scales 1 --draws 20 --c-sf-count 3 --out o_plan
run gsa                 o_gsa       gsa --threads 1 --study gsa.json --out o_gsa
run gsa-design-only     o_gsad      gsa --study gsa.json --design-only --out o_gsad
run gsa-shard           o_gsa0      gsa --threads 1 --study gsa.json --shard 0/2 --out o_gsa0
"$F" gsa --threads 1 --study gsa.json --shard 1/2 --out o_gsa1 >/dev/null 2>&1
run merge               o_merge     merge o_gsa0 o_gsa1 --out o_merge
run gsa-analyze         o_gsaa      gsa --analyze o_gsa --out o_gsaa
run identify            o_id        identify --study $S/identify_nominal.json --recording rec.csv --estimate arm.M_ext_kg --out o_id
run export              o_ex.mat    export --mat o_ex.mat o_sim
run reproduce-quick     o_rep       reproduce --quick --threads 1 --out o_rep
run plot                o_sim       plot o_sim
echo "work folder: $W"
