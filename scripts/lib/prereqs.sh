# Shared by scripts/demo.sh, scripts/record.sh and scripts/replay.sh (sourced): the face and
# speaker databases of a simulated scene's people, cached per scene in out/cache/<scene>/
# (SIGTRACK_CACHE_DIR), so the demo, record and replay share one copy. The caller sets bin (with
# sig-scene, sig-face and sig-speaker), SIGTRACK_CONFIG_DIR, SIG_DATA_DIR and defines die().
# Sets: faces, speakers, people (sig-scene people's lines: name, face folder, the scene's face
# images, voice folder, the scene's voice files; tab-separated).
#
# Every person is enrolled on material the scene never shows or plays (sim/README.md, "Material
# held out from enrolment"): the face on the other images of their face folder (ORL: 1..5 when the
# scene shows 6..10), the voice on the first 300 s of their voice folder with the scene's own
# files left out (--exclude). The speakers' background model is trained on the packaged voices
# nobody in the scene has (300 s each); when fewer than three are left (a scene with four of the
# five voices), on the first 300 s of all five, the scene's files again left out: a universal
# model of the few voices there are, never of the scene's recordings.

cache=${SIGTRACK_CACHE_DIR:-$root/out/cache}
mkdir -p "$cache"
# The five distinct packaged voices (../shared/DATA.md). es_MX_f_Allison is en_US_f_Allison in
# Spanish: never a background voice.
packaged_voices=(fr_CA_f_June ru_RU_f_IvrvoiceRU it_IT_f_Menardi it_IT_m_Carlo en_US_f_Allison)
voice_root=/usr/share/asterisk/sounds

stale() {  # stale TARGET DEPENDENCY...: the target is missing or older than one dependency
  [ -e "$1" ] || return 0
  local t=$1
  shift
  for d in "$@"; do [ "$d" -nt "$t" ] && return 0; done
  return 1
}
lists_all() {  # lists_all "NAMES" COMMAND...: the database lists every name (read whole: no SIGPIPE)
  local names=$1 listing n
  shift
  listing=$("$@" 2>/dev/null) || return 1
  for n in $names; do grep -qw -- "$n" <<<"$listing" || return 1; done
}
in_list() {  # in_list WORD "COMMA,SEPARATED": the word is one of the list's items
  [[ ",$2," == *",$1,"* ]]
}

prepare_databases() {  # prepare_databases SCENE.yaml
  local scene=$1 key seen voiced dir rows
  key=$(basename "$scene" .yaml)
  dir=$cache/$key
  mkdir -p "$dir"
  people=$("$bin/sig-scene" people "$scene" 2>"$dir/people.log") ||
    die "sig-scene people $scene failed: $dir/people.log"
  [ -n "$people" ] || die "$scene has no people to enrol"
  seen=$(awk -F'\t' '$2 != "" { print $1 }' <<<"$people" | tr '\n' ' ')    # people with a face
  voiced=$(awk -F'\t' '$4 != "" { print $1 }' <<<"$people" | tr '\n' ' ')  # people who talk
  rows=$(tr '\t' '\037' <<<"$people")  # a separator that, unlike a tab, keeps empty fields
  faces=$dir/faces.db
  speakers=$dir/speakers.db
  local name face_dir face_used voice_dir voice_used f
  local -a exclude=() scene_voices=()
  while IFS=$'\037' read -r name face_dir face_used voice_dir voice_used; do
    [ -n "$voice_dir" ] || continue
    for f in ${voice_used//,/ }; do exclude+=("$voice_dir/$f"); done
    scene_voices+=("$(basename "$voice_dir")")
  done <<<"$rows"
  [ "${#exclude[@]}" -eq 0 ] || exclude=(--exclude "${exclude[@]}")

  if stale "$faces" "$SIGTRACK_CONFIG_DIR/face.yaml" "$scene" ||
    ! lists_all "$seen" "$bin/sig-face" --db "$faces" list; then
    rm -f "$faces"
    : >"$dir/face-enroll.log"
    while IFS=$'\037' read -r name face_dir face_used voice_dir voice_used; do
      [ -n "$face_dir" ] || continue
      [ -d "$face_dir" ] || die "$face_dir is missing: set SIG_DATA_DIR to the folder holding data/"
      local -a images=()
      while IFS= read -r f; do
        in_list "$(basename "$f")" "$face_used" || images+=("$f")
      done < <(find "$face_dir" -maxdepth 1 -type f \( -name '*.pgm' -o -name '*.png' -o \
        -name '*.jpg' \) | sort -V)
      [ "${#images[@]}" -gt 0 ] ||
        die "$face_dir holds no image the scene does not show: nothing to enrol $name on"
      "$bin/sig-face" --db "$faces" enroll --name "$name" "${images[@]}" \
        >>"$dir/face-enroll.log" 2>&1 || {
        rm -f "$faces"
        die "face enrolment of $name failed: $dir/face-enroll.log"
      }
      echo "  face $name: ${#images[@]} images of $face_dir the scene does not show"
    done <<<"$rows"
  fi

  if stale "$speakers" "$SIGTRACK_CONFIG_DIR/speaker.yaml" "$scene" ||
    ! lists_all "$voiced" "$bin/sig-speaker" --db "$speakers" list; then
    local v
    local -a background=()
    for v in "${packaged_voices[@]}"; do
      [ -d "$voice_root/$v" ] || die "$voice_root/$v is missing: install the voices (scripts/setup.sh)"
      in_list "$v" "$(
        IFS=,
        echo "${scene_voices[*]}"
      )" || background+=("$voice_root/$v")
    done
    if [ "${#background[@]}" -lt 3 ]; then
      background=()
      for v in "${packaged_voices[@]}"; do background+=("$voice_root/$v"); done
    fi
    rm -f "$speakers"
    "$bin/sig-speaker" --db "$speakers" train-ubm --max-seconds 300 \
      "${exclude[@]}" -- "${background[@]}" >"$dir/speaker-enroll.log" 2>&1 || {
      rm -f "$speakers"
      die "speaker background model failed: $dir/speaker-enroll.log"
    }
    echo "  speaker background model: $(for b in "${background[@]}"; do basename "$b"; done |
      tr '\n' ' ')"
    while IFS=$'\037' read -r name face_dir face_used voice_dir voice_used; do
      [ -n "$voice_dir" ] || continue
      [ -d "$voice_dir" ] || die "$voice_dir is missing: install the voices (scripts/setup.sh)"
      "$bin/sig-speaker" --db "$speakers" enroll --name "$name" --max-seconds 300 \
        "${exclude[@]}" -- "$voice_dir" >>"$dir/speaker-enroll.log" 2>&1 || {
        rm -f "$speakers"
        die "speaker enrolment of $name failed: $dir/speaker-enroll.log"
      }
      echo "  voice $name: first 300 s of $voice_dir less the scene's files"
    done <<<"$rows"
  fi
}
