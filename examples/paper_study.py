"""The paper's study through the FMU (docs/model.md §10): which fault is detectable on gears of a
given quality? It lives in the installed package (geardyn.study; also the `geardyn-study` command);
`./run.sh` runs it. Arguments: --out DIR, --seeds N, --grades 7,10, --scheduler ADDRESS, --contact LAW.

    .venv/bin/python examples/paper_study.py [arguments]
"""
from geardyn.study import main

if __name__ == "__main__":
    main()
