# Shared by scripts/demo.sh, scripts/record.sh and scripts/replay.sh (sourced): the face and
# speaker databases, cached in out/cache/ (SIGTRACK_CACHE_DIR), so the demo,
# record and replay share one copy. The caller sets bin, SIGTRACK_CONFIG_DIR,
# SIG_DATA_DIR and defines die(). Sets: faces, speakers.

cache=${SIGTRACK_CACHE_DIR:-$root/out/cache}
mkdir -p "$cache"

stale() {  # stale TARGET DEPENDENCY...: the target is missing or older than one dependency
  [ -e "$1" ] || return 0
  local t=$1
  shift
  for d in "$@"; do [ "$d" -nt "$t" ] && return 0; done
  return 1
}
lists_mr_b() {  # lists_mr_b COMMAND...: the database lists both people (read whole: no SIGPIPE)
  local listing
  listing=$("$@" 2>/dev/null) || return 1
  grep -qw mr_a <<<"$listing" && grep -qw mr_b <<<"$listing"
}

# The demo's databases: mr_a = ORL s5 1..5 / Carlo, mr_b = ORL s12 1..5 / Allison (demo.sh).
prepare_databases() {
  faces=$cache/faces.db
  local orl=$SIG_DATA_DIR/data/orl_faces
  if stale "$faces" "$SIGTRACK_CONFIG_DIR/face.yaml" ||
    ! lists_mr_b "$bin/sig-face" --db "$faces" list; then
    [ -d "$orl" ] || die "$orl is missing: set SIG_DATA_DIR to the folder holding data/orl_faces"
    rm -f "$faces"
    {
      "$bin/sig-face" --db "$faces" enroll --name mr_a "$orl"/s5/{1,2,3,4,5}.pgm &&
        "$bin/sig-face" --db "$faces" enroll --name mr_b "$orl"/s12/{1,2,3,4,5}.pgm
    } >"$cache/face-enroll.log" 2>&1 || {
      rm -f "$faces"
      die "face enrolment failed: $cache/face-enroll.log"
    }
  fi
  local snd=/usr/share/asterisk/sounds v
  speakers=$cache/speakers.db
  if stale "$speakers" "$SIGTRACK_CONFIG_DIR/speaker.yaml" ||
    ! lists_mr_b "$bin/sig-speaker" --db "$speakers" list; then
    for v in fr_CA_f_June ru_RU_f_IvrvoiceRU it_IT_f_Menardi it_IT_m_Carlo en_US_f_Allison; do
      [ -d "$snd/$v" ] || die "$snd/$v is missing: install the Asterisk voices (scripts/setup.sh)"
    done
    rm -f "$speakers"
    {
      "$bin/sig-speaker" --db "$speakers" train-ubm --max-seconds 300 \
        "$snd/fr_CA_f_June" "$snd/ru_RU_f_IvrvoiceRU" "$snd/it_IT_f_Menardi" &&
        "$bin/sig-speaker" --db "$speakers" enroll --name mr_a --max-seconds 300 "$snd/it_IT_m_Carlo" &&
        "$bin/sig-speaker" --db "$speakers" enroll --name mr_b --max-seconds 300 "$snd/en_US_f_Allison"
    } >"$cache/speaker-enroll.log" 2>&1 || {
      rm -f "$speakers"
      die "speaker database failed: $cache/speaker-enroll.log"
    }
  fi
}
