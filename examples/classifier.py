"""A labelled dataset into a classifier (README, "Ensembles"): healthy against faulty gears by a
logistic regression on log kurtosis and log FM4, trained on some gear pairs and scored on others.

    .venv/bin/pip install -r requirements-classifier.txt    # scikit-learn, an optional extra
    .venv/bin/geardyn-ensemble examples/designs/classifier.toml --out out/classifier
    .venv/bin/python examples/classifier.py out/classifier

A seed names the same gear pair in every fault case, so the split is by seed: a pair is either
in the training set or in the test set, healthy and faulty alike.
"""
import sys

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.metrics import accuracy_score, roc_auc_score

from geardyn import ensemble


def main(path):
    m = ensemble.open(path).members
    x = np.log(m[["sa.kurtosis", "sa.fm4"]].to_numpy())
    y = (m["fault.diameter"] > 0).to_numpy()
    seeds = np.sort(m["seed"].unique())
    test_seeds = seeds[:: 3]  # every third pair is held out
    test = m["seed"].isin(test_seeds).to_numpy()
    model = LogisticRegression(class_weight="balanced").fit(x[~test], y[~test])
    p = model.predict_proba(x[test])[:, 1]
    print(f"{len(m)} members; trained on {len(seeds) - len(test_seeds)} gear pairs, tested on {len(test_seeds)}")
    print(f"test accuracy {accuracy_score(y[test], p > 0.5):.2f}, ROC AUC {roc_auc_score(y[test], p):.2f}")
    for d in sorted(m["fault.diameter"].unique()):
        sel = test & (m["fault.diameter"] == d).to_numpy()
        print(f"  fault {d * 1e3:.1f} mm: called faulty {np.mean(p[sel[test]] > 0.5):.2f} of {sel.sum()} test members")
    return model


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/classifier")
