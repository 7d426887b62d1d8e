_quatcli_completion() {
    local IFS=$'\n'
    local response line word strip=0

    line="${COMP_LINE:0:COMP_POINT}"
    response=$(env COMP_LINE="$line" COMP_POINT=${#line} _QUATCLI_COMPLETE=bash_complete $1)
    word="${line##*[[:space:]]}"
    if [[ $COMP_WORDBREAKS == *:* ]]; then
        local replaced="${word##*[:=]}"
        strip=$(( ${#word} - ${#replaced} ))
    fi

    for completion in $response; do
        IFS=',' read type value <<< "$completion"

        if [[ $type == 'dir' ]]; then
            COMPREPLY=()
            compopt -o dirnames
        elif [[ $type == 'file' ]]; then
            COMPREPLY=()
            compopt -o default
        elif [[ $type == 'plain' ]]; then
            COMPREPLY+=("${value:$strip}")
        fi
    done
    # A kind prefix such as q: or e:ZYX: is not finished: no space after it.
    if [[ ${#COMPREPLY[@]} -eq 1 && ${COMPREPLY[0]} == *: ]]; then
        compopt -o nospace
    fi

    return 0
}

_quatcli_completion_setup() {
    complete -o nosort -F _quatcli_completion quatcli
}

_quatcli_completion_setup;
