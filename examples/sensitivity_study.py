"""Which modelling choice hides F1 on set B (docs/results.md)? It lives in the installed package
(geardyn.sensitivity; also the `geardyn-sensitivity` command).

    .venv/bin/python examples/sensitivity_study.py [arguments]
"""
from geardyn.sensitivity import main

if __name__ == "__main__":
    main()
