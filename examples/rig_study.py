"""The paper's experiment in simulation: the test rig (Motor, GearDyn, Brake) as a co-simulation.
The study lives in the installed package (geardyn.rig_study; also the `geardyn-rig` command).

    .venv/bin/python examples/rig_study.py [--out DIR] [--step 4e-5] [--engine container|ssp]
"""
from geardyn.rig_study import main

if __name__ == "__main__":
    main()
