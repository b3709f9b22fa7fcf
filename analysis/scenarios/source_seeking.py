"""The Chapter 3 presets as ``hybridkit run`` scenarios (``fig3-7``, ``fig3-8``, ``figA-1`` ...).

Each run computes the Section 3-3 characteristics (printed beside the
thesis's where the thesis tabulates them: ``fig3-8`` has no table), the three
plots of Fig. 3-7 (all trajectories, distance to source, mean trajectory
with standard deviation) as one figure, and the ``metrics.json`` records.
"""

from __future__ import annotations

import dataclasses
from functools import partial

from analysis.metrics import ensemble_metrics
from analysis.scenarios._contract import (
    Progress,
    RunOptions,
    Scenario,
    ScenarioResult,
    Workload,
)
from analysis.seeking import (
    SUMMARY_KEYS,
    SeekingRuns,
    comparison_table,
    plot_distances,
    plot_mean_trajectory,
    plot_trajectories,
    resolve_engine,
    resolve_run_backend,
    run_preset,
    sample_count,
)
from models.presets import Preset, get_preset, list_presets

__all__ = ["BYTES_PER_SAMPLE", "check", "preset_for", "run", "scenarios", "workload"]

#: Memory one run's sample costs, all copies included: the engine's history
#: (pose and time), the per-run trajectory and the metrics' temporaries,
#: 16 float64 values in all. Measured: 200 runs x 12001 samples of fig3-8
#: (ensemble engine, metrics and figure) raise the peak by 267 MiB; this
#: estimates 293 MiB.
BYTES_PER_SAMPLE = 16 * 8


def preset_for(name: str, options: RunOptions) -> Preset:
    """The preset ``name`` with the user's ``--runs``, ``--seed``, ``--t-final`` and reading.

    The reading profile (``options.profile``) sets Eq. 3-2.1's difference
    equation and, unless ``--plant`` is given, the vehicle.

    Parameters
    ----------
    name : str
        A preset of :func:`models.presets.list_presets`.
    options : RunOptions
        The user's options; ``None`` fields keep the preset's values.

    Returns
    -------
    Preset
        A copy of the preset with the options applied.

    Examples
    --------
    >>> preset_for("fig3-7", RunOptions(runs=2)).n_runs
    2
    """
    preset = get_preset(name)
    profile = options.profile
    changes = {"params": profile.seeking(preset.params)}
    if options.t_final is not None:
        changes["t_final"] = options.t_final
    if options.runs is not None:
        changes["n_runs"] = options.runs
    if options.seed is not None:
        changes["seed"] = options.seed
    if (options.plant or profile.seeking_plant) == "kinematic":
        changes["drive"] = None
    return dataclasses.replace(preset, **changes)


def workload(preset: Preset, model: str, periods: tuple[float, ...] | None = None) -> Workload:
    """Progress total and memory estimate of running ``preset`` in ``model``.

    Parameters
    ----------
    preset : Preset
        The preset as it will run (runs, horizon).
    model : str
        ``"zoh"`` or ``"continuous"``.
    periods : tuple of float, optional
        Controller periods of the ZOH runs; default the preset's ``T``. The
        continuous model is costed as if sampled at the preset's ``T``.

    Returns
    -------
    Workload
        Total simulated seconds over the runs, and the memory of the largest
        of them: ``n_runs x (n + 1) samples x`` :data:`BYTES_PER_SAMPLE`.

    Examples
    --------
    >>> w = workload(preset_for("fig3-8", RunOptions()), "zoh")
    >>> w.total, w.memory
    (3000.0, 15361280)
    """
    periods = periods or (preset.params.T,)
    samples = max(sample_count(preset.t_final, T) + 1 for T in periods)
    total = len(periods) * preset.n_runs * preset.t_final
    return Workload(
        total=total,
        unit="s",
        memory=preset.n_runs * samples * BYTES_PER_SAMPLE,
        memory_basis=(
            f"{preset.n_runs} runs x {samples} samples x {BYTES_PER_SAMPLE} bytes; "
            f"{model} model, {preset.t_final:g} s sampled every {min(periods):g} s"
        ),
    )


def check(name: str, options: RunOptions) -> Workload:
    """Refuse options preset ``name`` cannot run with; state the run's workload.

    ``--t-final`` must be at least one controller period ``T`` (1/40 s): the
    metrics need two samples, the start and one after it.

    Parameters
    ----------
    name : str
        A preset of :func:`models.presets.list_presets`.
    options : RunOptions
        The user's options.

    Returns
    -------
    Workload
        See :func:`workload`.

    Raises
    ------
    ValueError
        Naming the flag: ``--t-final`` shorter than one period,
        ``--engine ensemble`` with ``--model continuous``, or ``--sensing``
        (Chapter 3 has no obstacle).

    Examples
    --------
    >>> check("fig3-7", RunOptions(t_final=1e-9))
    Traceback (most recent call last):
    ...
    ValueError: --t-final must be at least one controller period T = 0.025 s ..., got 1e-09
    """
    if options.sensing is not None or options.tracking is not None:
        raise ValueError(
            f"--sensing and --tracking apply to the obstacle scenarios of Chapter 4; "
            f"{name} has no obstacle"
        )
    preset = preset_for(name, options)
    T = preset.params.T
    if options.t_final is not None and options.t_final < T:
        raise ValueError(
            f"--t-final must be at least one controller period T = {T:g} s "
            f"(the metrics need two samples), got {options.t_final:g}"
        )
    model = options.model or "zoh"
    if model == "continuous" and options.engine == "ensemble":
        raise ValueError(
            "--engine ensemble runs sampled-data models only; with --model continuous "
            "use --engine simulate"
        )
    engine = resolve_engine(model, options.engine)
    try:
        resolve_run_backend(preset, model, engine, options.backend or "auto")
    except ValueError as error:
        raise ValueError(f"--backend {options.backend}: {error}") from None
    return workload(preset, model)


def _figure(runs: SeekingRuns):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(16, 5), dpi=130, layout="constrained")
    axes = fig.subplots(1, 3)
    plot_trajectories(runs, ax=axes[0])
    plot_distances(runs, ax=axes[1])
    plot_mean_trajectory(runs, ax=axes[2])
    fig.suptitle(f"{runs.preset.figure}: {runs.preset.description} ({runs.model})")
    return fig


def run(name: str, options: RunOptions, progress: Progress | None = None) -> ScenarioResult:
    """Run preset ``name``: simulate, compute the metrics, plot, and assemble the result.

    Parameters
    ----------
    name : str
        A preset of :func:`models.presets.list_presets`.
    options : RunOptions
        The user's options (checked by :func:`check`).
    progress : callable, optional
        Called with simulated seconds completed (see
        :func:`analysis.seeking.run_preset`); default None.

    Returns
    -------
    ScenarioResult
        Records per run, the summary, the thesis's values (None where it
        prints no table) and the figure ``NAME.png``.
    """
    preset = preset_for(name, options)
    runs = run_preset(
        preset,
        model=options.model or "zoh",
        engine=options.engine,
        progress=progress,
        backend=options.backend or "auto",
    )
    metrics = ensemble_metrics(runs.runs, runs.source)
    poses = preset.initial_poses()
    records = [
        {
            "seed": preset.seed,
            "run": i,
            "initial_pose": poses[i].tolist(),
            "outcome": m.outcome.value,
            "time_to_source": m.time_to_source,
            "path_length": m.path_length,
            "convergence": m.convergence,
            "final_distance": m.final_distance,
            "total_path_length": m.total_path_length,
        }
        for i, m in enumerate(metrics.runs)
    ]
    summary = {key: getattr(metrics, key) for key in (*SUMMARY_KEYS, "final_distance", "n_reached")}
    parameters = {
        **{
            f.name: getattr(preset.params, f.name)
            for f in dataclasses.fields(preset.params)
            if f.name not in ("limits", "field", "actuator_lag")
        },
        "v_max": preset.params.limits.v_max,
        "omega_max": preset.params.limits.omega_max,
        "field": repr(preset.params.field),
        "initial_position": list(preset.initial_position),
        "n_runs": preset.n_runs,
        "t_final": preset.t_final,
        "seed": preset.seed,
        "heading_jitter_std": preset.heading_jitter_std,
        "model": runs.model,
        "plant": runs.plant,
        "engine": runs.engine,
        "inferred": list(preset.inferred),
    }
    thesis = dataclasses.asdict(preset.reported) if preset.reported is not None else None
    return ScenarioResult(
        preset=name,
        parameters=parameters,
        runs=records,
        summary=summary,
        table=comparison_table(preset, metrics, runs),
        thesis=thesis,
        figures={f"{name}.png": _figure(runs)},
        backend=runs.backend,
        reading=options.profile,
    )


def scenarios() -> tuple[Scenario, ...]:
    """One :class:`Scenario` per Chapter 3 preset, for the registry.

    Returns
    -------
    tuple of Scenario
        In the order of :func:`models.presets.list_presets`.

    Examples
    --------
    >>> scenarios()[0].name
    'fig3-7'
    """
    return tuple(
        Scenario(
            name,
            get_preset(name).description,
            partial(check, name),
            partial(run, name),
            backends=("numpy", "numba"),
        )
        for name in list_presets()
    )
