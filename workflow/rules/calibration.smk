# Calibration of paper250 to the paper's targets: mozzi.calibration fits the
# free parameters of config/calibration.yaml and writes the overlay
# results/calibration/paper250_calibrated.yaml (`base: paper250` + the fitted
# leaves), which common.smk turns into the set `paper250_calibrated`, analysed
# like a variant by the other rules. Switched by config["calibration"].
# The mode statements are judged on config["speeds"], the grid the calibrated
# set is analysed on, so that the calibration's verdicts are those of its
# paper_comparison.csv. The fit takes about 40 s on one core, the longest job
# of the workflow: it gets a priority so that it starts first and overlaps with
# the other sets.

CALIBRATION_OUTPUTS = {
    "overlay": CALIBRATED_OVERLAY,
    "parameters": f"{CALIBRATION_DIR}/calibration_parameters.csv",
    "residuals": f"{CALIBRATION_DIR}/calibration_residuals.csv",
    "sensitivity": f"{CALIBRATION_DIR}/calibration_sensitivity.csv",
    "levers": f"{CALIBRATION_DIR}/calibration_levers.csv",
    "scans": f"{CALIBRATION_DIR}/calibration_scans.csv",
    "holdout": f"{CALIBRATION_DIR}/holdout_comparison.csv",
    "summary": f"{CALIBRATION_DIR}/calibration_summary.json",
}


def _calibration_data_files(settings_path):
    """Data files the calibration settings name (targets, comparison sets), as inputs."""
    import yaml

    cfg = yaml.safe_load(Path(settings_path).read_text()) or {}
    targets = cfg.get("targets", {}) or {}
    files = [t["file"] for t in targets.values() if isinstance(t, dict) and t.get("file")]
    files += list((cfg.get("comparison_sets") or {}).values())
    return sorted(set(files))


def _calibration_args():
    words = []
    if CALIBRATION.get("max_nfev") is not None:
        words += ["--max-nfev", str(int(CALIBRATION["max_nfev"]))]
    if not CALIBRATION.get("sensitivity", True):
        words.append("--no-sensitivity")
    if not CALIBRATION.get("repair", True):
        words.append("--no-repair")
    return shlex.join(words)


if CALIBRATION_ON:

    rule calibrate:
        input:
            base=str(FILES[CALIBRATED].base),
            compiled=COMPILED_MODEL,
            settings=CALIBRATION["settings"],
            # target tables and the comparison sets of the held-out cross points
            data=_calibration_data_files(CALIBRATION["settings"]),
            src=stage_sources("calibrate"),
        output:
            **CALIBRATION_OUTPUTS,
        params:
            args=_calibration_args(),
            out=CALIBRATION_DIR,
            # the grid the calibrated set is analysed on: the mode statements are
            # judged there (a change of config["speeds"] reruns the calibration)
            speeds=f"{SPEEDS['start']} {SPEEDS['stop']} {SPEEDS['step']}",
        log:
            "logs/calibration/calibrate.log",
        priority: 100
        threads: 1
        resources:
            mem_mb=2000,
            runtime=20,
        shell:
            STAGE + " calibrate {input.base} {input.settings} "
            "{params.out} --speeds {params.speeds} {params.args} > {log} 2>&1"

    rule calibration_figures:
        input:
            sensitivity=CALIBRATION_OUTPUTS["sensitivity"],
            parameters=CALIBRATION_OUTPUTS["parameters"],
            src=stage_sources("calibration_figures"),
        output:
            heatmap=f"{CALIBRATION_DIR}/sensitivity_heatmap.png",
            data=f"{CALIBRATION_DIR}/sensitivity_heatmap.csv",
        log:
            "logs/calibration/figures.log",
        threads: 1
        resources:
            mem_mb=1000,
            runtime=5,
        shell:
            STAGE + " calibration-figures --sensitivity {input.sensitivity} "
            "--parameters {input.parameters} --out " + CALIBRATION_DIR + " > {log} 2>&1"
