# bash completion for safe-rl-bench: commands, each command's options, and the names of the
# algorithms and environments the plugins provide (read from `safe-rl-bench list`).
# Installed as <prefix>/share/bash-completion/completions/safe-rl-bench.

# The component names of one kind ("algorithm" or "environment") that `list` prints.
_safe_rl_bench_components() {
  "${COMP_WORDS[0]}" list 2>/dev/null | awk -v kind="$1" '
    /^[a-z]/ { current = $1 }
    /^    [a-z]/ { if (current == kind) print $1 }'
}

_safe_rl_bench() {
  local cur prev command word
  cur=${COMP_WORDS[COMP_CWORD]}
  prev=${COMP_WORDS[COMP_CWORD - 1]}
  command=
  for word in "${COMP_WORDS[@]:1:COMP_CWORD-1}"; do
    case "$word" in
      train | list | describe | check | eval | render | export | grid | leaderboard | tune) command=$word; break ;;
    esac
  done
  if [[ "$command" == grid ]]; then  # its subcommands: grid status OUT, grid cancel OUT
    for word in "${COMP_WORDS[@]:2:COMP_CWORD-2}"; do
      [[ "$word" == status || "$word" == cancel ]] && command="grid $word"
    done
  fi
  case "$prev" in
    --algo) COMPREPLY=($(compgen -W "$(_safe_rl_bench_components algorithm)" -- "$cur")); return ;;
    --env) COMPREPLY=($(compgen -W "$(_safe_rl_bench_components environment)" -- "$cur")); return ;;
    --plugin-dir | --out | --resume) COMPREPLY=($(compgen -d -- "$cur")); return ;;
    --config | -o | --output) COMPREPLY=($(compgen -f -- "$cur")); return ;;
    --format) COMPREPLY=($(compgen -W "json md text" -- "$cur")); return ;;
    --backend) COMPREPLY=($(compgen -W "local slurm" -- "$cur")); return ;;
    --mode) COMPREPLY=($(compgen -W "mean sample" -- "$cur")); return ;;
    --checkpoint) COMPREPLY=($(compgen -W "latest" -- "$cur")); return ;;
  esac
  local options
  case "$command" in
    "") options="train list describe check eval render export grid leaderboard tune --plugin-dir --version --help" ;;
    train) options="--algo --env --seed --iterations --trace-iterations --set --config --out --resume --stop-after --help" ;;
    describe)
      options="--json --help host $(_safe_rl_bench_components algorithm) $(_safe_rl_bench_components environment)" ;;
    grid) options="status cancel --jobs --dry-run --format --backend --partition --time --cpus-per-run --max-concurrent --signal-seconds --sbatch-arg --help" ;;
    "grid status") options="--wait --format --interval --help" ;;
    "grid cancel") options="--help" ;;
    leaderboard) options="-o --output --format --reference --window --help" ;;
    tune) options="--jobs --help" ;;
    list) options="--help" ;;
    check) options="--set --help" ;;
    eval) options="--episodes --mode --seed --checkpoint --set --name --help" ;;
    export) options="--out --checkpoint --help" ;;
    render) options="--out --episodes --width --height --fps --camera --checkpoint --set --help" ;;
  esac
  COMPREPLY=($(compgen -W "$options" -- "$cur"))
  if [[ ${#COMPREPLY[@]} -eq 0 && "$command" =~ ^(grid|tune|leaderboard|check)$ ]]; then
    COMPREPLY=($(compgen -f -- "$cur"))
  elif [[ ${#COMPREPLY[@]} -eq 0 && "$command" =~ ^(eval|export|render|grid\ status|grid\ cancel)$ ]]; then
    COMPREPLY=($(compgen -d -- "$cur"))
  fi
}
complete -F _safe_rl_bench safe-rl-bench
