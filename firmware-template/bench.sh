#!/usr/bin/env bash
# The firmware benchmark table: every reservoir form x module -> instructions per control step,
# per recurrent weight and control rate at 168 MHz, plus flash and RAM. One command:
#   firmware-template/bench.sh
exec "$(dirname "$0")/run-ci.sh" --forms
