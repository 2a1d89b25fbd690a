# Linear models -> modes; mode shapes -> screw axes, centrodes and cross points;
# benchmark validation; side-by-side comparison of the base set and its variants.


rule modes:
    input:
        models="results/{name}/linear_models.npz",
        published=PUBLISHED["modes"],
        src=stage_sources("modes"),
    output:
        eigenvalues="results/{name}/modes/eigenvalues.csv",
        modes="results/{name}/modes/modes.csv",
        shapes="results/{name}/modes/mode_shapes.csv",
        comparison="results/{name}/modes/paper_comparison.csv",
        root_locus="results/{name}/modes/root_locus.png",
        manifest="results/{name}/modes/figures.json",
    params:
        compass=speeds_args(CENTRODE_SPEEDS),
        formats=" ".join(config["figure_formats"]),
    log:
        "logs/{name}/modes.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=15,
    shell:
        STAGE + " modes --models {input.models} --published {input.published} "
        "--compass-speeds {params.compass} "
        "--formats {params.formats} --out results/{wildcards.name}/modes > {log} 2>&1"


def animation_args(wildcards):
    """The report's set animates its screw axes at the centrode speeds; the others do not."""
    if wildcards.name != REPORT_SET:
        return ""
    return "--animation-speeds " + speeds_args(CENTRODE_SPEEDS)


rule screw:
    input:
        params=set_inputs,
        shapes="results/{name}/modes/mode_shapes.csv",
        published=PUBLISHED["crosspoints"],
        src=stage_sources("screw"),
    output:
        crosspoints="results/{name}/screw/crosspoints.csv",
        comparison="results/{name}/screw/crosspoints_comparison.csv",
        manifest="results/{name}/screw/figures.json",
    params:
        args=set_args,
        speeds=speeds_args(CENTRODE_SPEEDS),
        screw_axis_speed=SCREW_AXIS_SPEED,
        formats=" ".join(config["figure_formats"]),
        animations=animation_args,
    log:
        "logs/{name}/screw.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=15,
    shell:
        STAGE + " screw {params.args} --mode-shapes {input.shapes} --published {input.published} "
        "--speeds {params.speeds} --screw-axis-speed {params.screw_axis_speed} "
        "--formats {params.formats} {params.animations} "
        "--out results/{wildcards.name}/screw > {log} 2>&1"


rule benchmark:
    input:
        compiled=COMPILED_MODEL,
        params=set_inputs,
        published=PUBLISHED["benchmark"],
        src=stage_sources("benchmark"),
    output:
        table="results/{name}/benchmark/benchmark_validation.csv",
        figure="results/{name}/benchmark/benchmark_eigenvalues.png",
    params:
        args=set_args,
        speeds=speeds_args(BENCHMARK["speeds"]) if BENCHMARK else "",
        tolerance=TOLERANCES["benchmark_relative"],
    log:
        "logs/{name}/benchmark.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        STAGE + " benchmark {params.args} --published {input.published} "
        "--speeds {params.speeds} --tolerance {params.tolerance} "
        "--out results/{wildcards.name}/benchmark > {log} 2>&1"


# the variants of the paper set's base (a variant of another set is analysed, not compared)
COMPARED = [PAPER_SET] + [v for v in VARIANTS
                          if v != PAPER_SET and FILES[v].base == FILES[PAPER_SET].base]
if CALIBRATED and CALIBRATION.get("in_comparison", True):
    COMPARED.append(CALIBRATED)


rule compare:
    input:
        modes=expand("results/{name}/modes/modes.csv", name=COMPARED),
        crosspoints=expand("results/{name}/screw/crosspoints.csv", name=COMPARED),
        published=PUBLISHED["crosspoints"],
        src=stage_sources("compare"),
    output:
        crosspoints="results/comparison/crosspoints_side_by_side.csv",
        modes="results/comparison/modes_side_by_side.csv",
        root_loci="results/comparison/root_loci.png",
    params:
        names=shlex.join(COMPARED),
        speeds=speeds_args(CENTRODE_SPEEDS),
    log:
        "logs/comparison.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    shell:
        STAGE + " compare --names {params.names} --modes {input.modes} "
        "--crosspoints {input.crosspoints} --published {input.published} "
        "--speeds {params.speeds} --out results/comparison > {log} 2>&1"
