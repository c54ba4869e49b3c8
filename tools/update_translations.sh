#!/usr/bin/env bash
# Refresh translations/app_*.ts from the widgets' tr() strings (existing translations kept),
# then compile them to .qm. Translate new strings in Qt Linguist (.venv/bin/pyside6-linguist)
# or by editing the .ts, then run this again. tests/test_translations.py fails when either
# file is out of date with the sources.
set -euo pipefail
cd "$(dirname "$0")/.."
for ts in translations/app_*.ts; do
    .venv/bin/pyside6-lupdate app/widgets/*.py app/widgets/*/*.py -ts "$ts" -no-obsolete
    .venv/bin/pyside6-lrelease "$ts" -qm "${ts%.ts}.qm"
done
