"""The worst residual of each equation a CSV check evaluates row by row, and its verdict: shared
by check_closed_form_csv.py and check_crane_inverse_csv.py."""


class Residuals:
    def __init__(self):
        self.worst = {}

    def check(self, name, value):
        """One row's residual of the equation `name`."""
        self.worst[name] = max(self.worst.get(name, 0.0), abs(value))

    def verdict(self, tolerance):
        """Prints PASS or FAIL per equation; 0 when every worst residual is below `tolerance`
        (and some equation was checked), else 1: the exit code of the check."""
        ok = True
        for name, w in self.worst.items():
            good = w < tolerance
            ok &= good
            print(("PASS " if good else "FAIL ") + f"{name}: max residual {w:.3g}")
        return 0 if ok and self.worst else 1
