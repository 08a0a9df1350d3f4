"""Identify a small experiment: two conditions, cells on three gels.

Runs at import (the test suite checks it); writes files only when run as a script:
``python examples/identify_experiment.py`` -> out/identified.csv, out/abacus.png,
out/population.png.
"""

import io

import pandas as pd

from confiner.identify import adaptation_check, identify_frame

# Diameters in µm, gel modulus in kPa, as a lab would type them in.
MEASUREMENTS = """cell_id,group,d0_um,df_um,e_gel_kpa,sigma_d_um
c1,control,15.2,18.9,1,0.3
c2,control,14.1,19.6,5,0.3
c3,control,16.0,25.1,10,0.3
c4,control,15.5,18.4,1,0.3
c5,control,13.8,19.9,5,0.3
t1,treated,15.0,20.7,1,0.3
t2,treated,14.6,24.8,5,0.3
t3,treated,15.8,28.3,10,0.3
t4,treated,14.9,20.2,1,0.3
t5,treated,15.1,not measured,5,0.3
"""

measurements = pd.read_csv(io.StringIO(MEASUREMENTS))
results = identify_frame(measurements)  # shipped default curve (axisymmetric)
adaptation = adaptation_check(results, by="group")

if __name__ == "__main__":
    from confiner.charts import plot_abacus, plot_population
    from confiner.curves import default_curve

    columns = ["cell_id", "group", "lambda_d", "e_cell_pa", "e_cell_low_pa", "e_cell_high_pa"]
    print(results[[*columns, "status"]].to_string(index=False))
    for report in adaptation:
        print(report.group, report.verdict, f"E_cell ~ {report.e_cell_pa:.0f} Pa")
    results.to_csv("out/identified.csv", index=False)
    plot_abacus(default_curve(), "out/abacus.png", cells=results)
    plot_population(results, "out/population.png")
