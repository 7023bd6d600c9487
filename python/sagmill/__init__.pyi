from ._sagmill import (
    Fit as Fit,
    InputError as InputError,
    Mill as Mill,
    SimulationError as SimulationError,
    control as control,
    dem_report as dem_report,
    fit as fit,
    get_threads as get_threads,
    predict as predict,
    provenance as provenance,
    set_threads as set_threads,
    sweep_plan as sweep_plan,
    sweep_run as sweep_run,
    sweep_status as sweep_status,
    sweep_tables as sweep_tables,
    theory as theory,
)

__version__: str
