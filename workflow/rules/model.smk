# Parameter set -> derived quantities and side view; trim and linearise.
# The numeric model is derived and compiled once (compile_model) before the jobs
# that trim, linearise or simulate: each of them takes COMPILED_MODEL as an input.

COMPILED_MODEL = "results/model/compiled.json"


rule compile_model:
    input:
        src=stage_sources("compile"),
    output:
        stamp=COMPILED_MODEL,
    params:
        # any valid set exercises the compiled code; it is not an input, so that
        # editing a parameter file does not rerun the compilation
        args=shlex.join(["--params", str(FILES[PAPER_SET].base), "--name", PAPER_SET]),
    log:
        "logs/model/compile_model.log",
    priority: 200
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        STAGE + " compile {params.args} --out {output.stamp} > {log} 2>&1"


rule parameterise:
    input:
        params=set_inputs,
        src=stage_sources("parameterise"),
    output:
        json="results/{name}/derived.json",
        csv="results/{name}/derived.csv",
        table="results/{name}/parameters.csv",
        png="results/{name}/side_view.png",
        svg="results/{name}/side_view.svg",
    params:
        args=set_args,
    log:
        "logs/{name}/parameterise.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    shell:
        STAGE + " parameterise {params.args} --out results/{wildcards.name} > {log} 2>&1"


rule linearise:
    input:
        compiled=COMPILED_MODEL,
        params=set_inputs,
        src=stage_sources("linearise"),
    output:
        models="results/{name}/linear_models.npz",
        trims="results/{name}/trims.csv",
    params:
        args=set_args,
        start=SPEEDS["start"],
        stop=SPEEDS["stop"],
        step=SPEEDS["step"],
    log:
        "logs/{name}/linearise.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=15,
    shell:
        STAGE + " linearise {params.args} --start {params.start} "
        "--stop {params.stop} --step {params.step} --out results/{wildcards.name} > {log} 2>&1"
