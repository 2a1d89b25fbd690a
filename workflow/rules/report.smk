# Everything -> results/report/report.html and report.pdf.


def report_inputs(wildcards):
    files = {
        "derived": expand("results/{name}/derived.json", name=ANALYSED),
        "modes": expand("results/{name}/modes/figures.json", name=ANALYSED),
        "screw": expand("results/{name}/screw/figures.json", name=ANALYSED),
        "params": PARAM_FILES,
        "src": stage_sources("report"),
        "published_crosspoints": PUBLISHED["crosspoints"],
        "published_planes": PUBLISHED["planes"],
    }
    if len(COMPARED) > 1:
        files["comparison"] = "results/comparison/crosspoints_side_by_side.csv"
    if CALIBRATED:
        files["calibration"] = list(CALIBRATION_OUTPUTS.values()) + [
            f"{CALIBRATION_DIR}/sensitivity_heatmap.png",
            f"{CALIBRATION_DIR}/sensitivity_heatmap.csv",
        ]
        if CALIBRATION.get("notes"):
            files["calibration_notes"] = CALIBRATION["notes"]
    if IDENTIFICATION_ON:
        files["identification"] = list(IDENTIFICATION_OUTPUTS.values())
    if BENCHMARK is not None:
        files["benchmark"] = f"results/{BENCHMARK['set']}/benchmark/benchmark_validation.csv"
    if STUDIES:
        files["studies"] = [f for name in STUDIES for f in study_files(name)]
    return files


def _rebuild_command():
    """The command that rebuilds the report (config paths relative to the working folder)."""
    words = ["snakemake"]
    for path in workflow.overwrite_configfiles:
        path = Path(path).resolve()
        if path.is_relative_to(Path.cwd()):
            path = path.relative_to(Path.cwd())
        words += ["--configfile", str(path)]
    return shlex.join(words)


REBUILD_COMMAND = _rebuild_command()


rule report:
    input:
        unpack(report_inputs),
    output:
        html="results/report/report.html",
        pdf="results/report/report.pdf",
    params:
        # the set the report compares with the paper (sections 1-5); the variant
        # comparison's sets, its base set PAPER_SET first
        headline=REPORT_SET,
        compared=shlex.join(COMPARED),
        sets=" ".join(SETS),
        variants=" ".join(VARIANTS),
        calibration=(
            shlex.join(
                ["--calibrated-set", CALIBRATED, "--calibration", CALIBRATION_DIR]
                + (["--calibration-notes", CALIBRATION["notes"]] if CALIBRATION.get("notes") else [])
            )
            if CALIBRATED
            else ""
        ),
        benchmark=f"--benchmark-set {BENCHMARK['set']}" if BENCHMARK else "",
        identification=(
            f"--identification-set {shlex.quote(IDENTIFICATION_SET)}" if IDENTIFICATION_ON else ""
        ),
        studies=(
            "--studies " + shlex.join(study_folder(name) for name in STUDIES) if STUDIES else ""
        ),
        crosspoint_tolerance=TOLERANCES["crosspoint_m"],
        benchmark_tolerance=TOLERANCES["benchmark_relative"],
        command=shlex.quote(REBUILD_COMMAND),
        param_files=" ".join(PARAM_FILES + ([CALIBRATED_OVERLAY] if CALIBRATED else [])),
    log:
        "logs/report.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        STAGE + " report --results results --sets {params.sets} "
        "--variants {params.variants} --paper-set {params.headline} --compared {params.compared} "
        "{params.benchmark} {params.calibration} {params.identification} {params.studies} "
        "--param-files {params.param_files} --crosspoint-tolerance {params.crosspoint_tolerance} "
        "--benchmark-tolerance {params.benchmark_tolerance} "
        "--published-crosspoints {input.published_crosspoints} "
        "--published-planes {input.published_planes} --command {params.command} "
        "--out results/report > {log} 2>&1"
