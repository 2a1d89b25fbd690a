# Parameter studies (config["studies"]: names of config/studies/<name>.yaml): each
# study spreads leaves of an analysed set, draws its samples (study_samples), runs
# them in batches of batch_size samples, one job per batch (study_batch), and
# gathers quantiles, shares, sensitivities and figures (study_gather) into
# results/studies/<name>/. Every study file is validated here, before any job: a
# bad path or distribution stops the run with <file>: <field>: <problem>.
# `snakemake studies` builds the configured studies alone.

from mozzi.parameters import ParameterError
from mozzi.stages.sets import merged_content
from mozzi.studies.spec import load_study, locate_all, speed_problems

STUDIES = [str(s) for s in (config.get("studies") or [])]
STUDY_DIR = Path("config/studies")


def _study_specs():
    """The configured studies, validated; every problem of every study at once."""
    specs, problems = {}, []
    for name in STUDIES:
        path = STUDY_DIR / f"{name}.yaml"
        try:
            spec = load_study(path)
        except ParameterError as exc:
            problems += exc.problems
            continue
        if spec.base not in ANALYSED:
            problems.append(
                f"{path}: base: {spec.base!r} is not an analysed set; one of {', '.join(ANALYSED)}"
                + (" (paper250_calibrated needs calibration.enabled: true)" if not CALIBRATION_ON else "")
            )
            continue
        files = FILES[spec.base]
        # the calibrated overlay is written by a job: its leaves are those of the base file
        overlay = files.overlay if spec.base != CALIBRATED else None
        label = str(files.base) + (f" with overlay {overlay}" if overlay else "")
        try:
            locate_all(spec, merged_content(files.base, overlay), label)
        except ParameterError as exc:
            problems += exc.problems
        speeds = spec.speeds or CENTRODE_SPEEDS
        field = "speeds" if spec.speeds else "speeds (the centrode_speeds of the configuration)"
        problems += [f"{path}: {p}" for p in speed_problems(speeds, spec.sweep, field)]
        specs[name] = spec
    if problems:
        raise WorkflowError("invalid study files:\n" + "\n".join(problems))
    return specs


STUDY_SPECS = _study_specs()
STUDY_OUTPUTS = ("crosspoints_quantiles.csv", "tilts_quantiles.csv", "modes_quantiles.csv",
                 "statement_shares.csv", "sensitivities.csv", "failures.csv", "summary.json",
                 "figures.json")
BATCH_TABLES = ("modes", "crosspoints", "tilts", "statements", "failures")


def study_folder(name):
    return f"results/studies/{name}"


def study_files(name):
    """The files of a gathered study (the report reads them)."""
    files = STUDY_OUTPUTS + ("samples.csv", "parameters.csv")
    return [f"{study_folder(name)}/{f}" for f in files]


def study_set_inputs(wildcards):
    return [str(p) for p in FILES[STUDY_SPECS[wildcards.study].base].paths]


def study_set_args(wildcards):
    f = FILES[STUDY_SPECS[wildcards.study].base]
    args = ["--params", str(f.base), "--name", f.name]
    if f.overlay is not None:
        args += ["--overlay", str(f.overlay)]
    return shlex.join(args)


def study_speeds(wildcards):
    return speeds_args(STUDY_SPECS[wildcards.study].speeds or CENTRODE_SPEEDS)


def study_batch_dirs(wildcards):
    n = STUDY_SPECS[wildcards.study].n_batches
    return [f"{study_folder(wildcards.study)}/batches/{b:03d}" for b in range(n)]


def study_batch_tables(wildcards):
    return [f"{d}/{t}.csv" for d in study_batch_dirs(wildcards) for t in BATCH_TABLES]


wildcard_constraints:
    study="|".join(STUDIES) or "(?!)",
    batch=r"\d{3}",


rule study_samples:
    input:
        study=STUDY_DIR / "{study}.yaml",
        params=study_set_inputs,
        src=stage_sources("study_samples"),
    output:
        samples="results/studies/{study}/samples.csv",
        parameters="results/studies/{study}/parameters.csv",
    params:
        args=study_set_args,
    log:
        "logs/studies/{study}/samples.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    shell:
        STAGE + " study-samples --study {input.study} {params.args} "
        "--out results/studies/{wildcards.study} > {log} 2>&1"


rule study_batch:
    input:
        study=STUDY_DIR / "{study}.yaml",
        samples="results/studies/{study}/samples.csv",
        params=study_set_inputs,
        published=PUBLISHED["modes"],
        src=stage_sources("study_batch"),
    output:
        **{t: f"results/studies/{{study}}/batches/{{batch}}/{t}.csv" for t in BATCH_TABLES},
    params:
        args=study_set_args,
        speeds=study_speeds,
        batch=lambda wildcards: int(wildcards.batch),
    log:
        "logs/studies/{study}/batch_{batch}.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    shell:
        STAGE + " study-batch --study {input.study} {params.args} --samples {input.samples} "
        "--batch {params.batch} --speeds {params.speeds} --published-modes {input.published} "
        "--out results/studies/{wildcards.study}/batches/{wildcards.batch} > {log} 2>&1"


rule study_gather:
    input:
        study=STUDY_DIR / "{study}.yaml",
        samples="results/studies/{study}/samples.csv",
        batches=study_batch_tables,
        crosspoints=PUBLISHED["crosspoints"],
        planes=PUBLISHED["planes"],
        modes=PUBLISHED["modes"],
        src=stage_sources("study_gather"),
    output:
        [f"results/studies/{{study}}/{f}" for f in STUDY_OUTPUTS],
    params:
        batches=lambda wildcards: " ".join(study_batch_dirs(wildcards)),
        speeds=study_speeds,
        formats=" ".join(config["figure_formats"]),
    log:
        "logs/studies/{study}/gather.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        STAGE + " study-gather --study {input.study} --samples {input.samples} "
        "--batches {params.batches} --published-crosspoints {input.crosspoints} "
        "--published-planes {input.planes} --published-modes {input.modes} "
        "--speeds {params.speeds} --formats {params.formats} "
        "--out results/studies/{wildcards.study} > {log} 2>&1"


rule studies:
    input:
        [f for name in STUDIES for f in study_files(name)],
