# Type stubs of `import ird` (python/bind_*.cpp; docs/python.md). Keyword defaults are the field
# lists' (include/ird/**: Serialize); python/tests/test_evaluation.py checks they agree.
from typing import Any, Iterator, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
have_ipopt: bool

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike
Envs = Union["World", "Environment", Sequence["Environment"]]

class Domain:
    """A family of environments sharing features and a proxy space."""

    @property
    def kind(self) -> str: ...
    @property
    def feature_names(self) -> list[str]: ...
    @property
    def num_features(self) -> int: ...
    @property
    def proxy_space(self) -> Tuple[FloatArray, FloatArray]:
        """(lower, upper), each (k,)."""
    @property
    def feasible_epsilon(self) -> float: ...
    def to_json(self) -> dict[str, Any]: ...
    def random_environments(self, count: int, seed: int = 1, prefix: str = "env-") -> World:
        """Random environments from one generator seeded `seed`, as `ird generate` draws them."""
    def parse_environment(self, environment: Mapping[str, Any]) -> Environment: ...

def GridDomain(**spec: Any) -> Domain:
    """The grid world; keywords as a world file's "domain" (GridSpec: weight_min, weight_max,
    random={rows, cols, min_present, max_present, patches, wall_fraction,
    min_start_goal_distance}, terrains=[{"name", "letter"}...])."""

def ArmDomain(**spec: Any) -> Domain:
    """The Jaco arm; keywords as an arm world's "domain" (ArmSpec: weight_min, weight_max,
    feasible_epsilon, planner={...})."""

def make_domain(spec: Mapping[str, Any]) -> Domain: ...
def domain_kinds() -> list[str]: ...

class Trajectory:
    @property
    def kind(self) -> str: ...
    @property
    def path(self) -> Optional[npt.NDArray[np.int32]]:
        """Grid: (n, 2) cells (row, col), start to goal."""
    @property
    def waypoints(self) -> Optional[FloatArray]:
        """Arm: (n, 7) joint angles (rad)."""
    @property
    def end_effector(self) -> Optional[FloatArray]:
        """Arm: (n, 3) end-effector positions (m)."""
    def to_json(self) -> dict[str, Any]: ...

class Plan:
    @property
    def features(self) -> FloatArray:
        """(k,)"""
    @property
    def status(self) -> str:
        """"optimal", "locally_optimal", "not_converged" or "infeasible"."""
    @property
    def message(self) -> str: ...
    @property
    def feasible(self) -> bool: ...
    @property
    def environment(self) -> str: ...
    @property
    def trajectory(self) -> Optional[Trajectory]: ...
    def reward(self, theta: ArrayLike) -> float: ...

class Environment:
    @property
    def name(self) -> str: ...
    @property
    def domain(self) -> Domain: ...
    @property
    def features_present(self) -> list[bool]: ...
    def plan(self, theta: ArrayLike) -> Plan:
        """The optimal trajectory under θ·φ; releases the GIL."""
    def fingerprint(self) -> str: ...
    def to_json(self) -> dict[str, Any]: ...
    def distance(self, a: Trajectory, b: Trajectory) -> float: ...

class World:
    def __init__(self, domain: Domain, environments: Sequence[Environment]) -> None: ...
    @property
    def domain(self) -> Domain: ...
    @property
    def environments(self) -> list[Environment]: ...
    @property
    def names(self) -> list[str]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Environment: ...
    def __iter__(self) -> Iterator[Environment]: ...
    def to_json(self) -> dict[str, Any]: ...
    def save(self, path: str) -> None: ...

def load_world(path: str) -> World: ...
def world_from_json(document: Mapping[str, Any]) -> World: ...

class ProxyTable:
    def __init__(
        self,
        features: ArrayLike,
        counts: Optional[ArrayLike] = None,
        assignment: Optional[ArrayLike] = None,
        name: str = "",
    ) -> None:
        """A table from arrays: features (n, k), counts (n,) or assignment (M,)."""
    @property
    def environment(self) -> str: ...
    @property
    def fingerprint(self) -> str: ...
    @property
    def features(self) -> FloatArray:
        """(distinct, k), a read-only view."""
    @property
    def counts(self) -> npt.NDArray[np.int32]: ...
    @property
    def assignment(self) -> npt.NDArray[np.int32]: ...
    @property
    def status(self) -> list[str]: ...
    @property
    def plan_counts(self) -> dict[str, int]: ...
    @property
    def trajectories(self) -> list[Trajectory]: ...
    @property
    def num_proxies(self) -> int: ...
    @property
    def num_distinct(self) -> int: ...

class Tables:
    def __init__(self, tables: Sequence[ProxyTable]) -> None: ...
    @property
    def proxies(self) -> FloatArray:
        """(M, k), a read-only view."""
    @property
    def seed(self) -> int: ...
    @property
    def tables(self) -> list[ProxyTable]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> ProxyTable: ...
    def status_note(self) -> str: ...
    def to_json(self) -> dict[str, Any]: ...
    def save(self, path: str) -> None: ...

def build_tables(envs: Envs, *, proxies: Union[int, ArrayLike] = 10000, seed: int = 1, threads: int = 0) -> Tables: ...
def load_tables(path: str, envs: Envs) -> Tables: ...

class Posterior:
    @property
    def draws(self) -> FloatArray:
        """(chains × samples, k), chain-major, a read-only view."""
    @property
    def chains(self) -> int: ...
    @property
    def mean(self) -> FloatArray: ...
    @property
    def sd(self) -> FloatArray: ...
    @property
    def summary(self) -> dict[str, Any]:
        """status, message, seed, acceptance, proposal_scale, rhat, ess, steps, wall_seconds."""
    @property
    def status(self) -> str: ...
    @property
    def is_success(self) -> bool: ...
    @property
    def mode(self) -> str: ...
    @property
    def beta(self) -> float: ...
    @property
    def feature_names(self) -> list[str]: ...
    def to_json(self) -> dict[str, Any]: ...
    def save(self, path: str) -> None: ...

def infer(
    envs: Envs,
    tables: Tables,
    proxies: ArrayLike,
    *,
    mode: Optional[str] = None,
    beta: float = 20.0,
    prior: Optional[Mapping[str, Any]] = None,
    joint_normaliser: str = "product",
    seed: int = 1,
    threads: int = 0,
    chains: int = 4,
    warmup: int = 2000,
    samples: int = 5000,
    thin: int = 2,
    initial_scale: float = 0.1,
    target_acceptance: float = 0.3,
    min_acceptance: float = 0.05,
    max_rhat: float = 1.05,
) -> Posterior:
    """Posterior of the true weights from designed proxies, as `ird infer` (same seeds, same draws)."""

def infer_from_tables(
    tables: Tables,
    observations: ArrayLike,
    *,
    table_index: Optional[Sequence[int]] = None,
    lower: ArrayLike,
    upper: ArrayLike,
    beta: float = 20.0,
    prior: Optional[Mapping[str, Any]] = None,
    joint_normaliser: str = "product",
    seed: int = 1,
    threads: int = 0,
    chains: int = 4,
    warmup: int = 2000,
    samples: int = 5000,
    thin: int = 2,
    initial_scale: float = 0.1,
    target_acceptance: float = 0.3,
    min_acceptance: float = 0.05,
    max_rhat: float = 1.05,
) -> Posterior:
    """Inference only, on feature tables you bring."""

def load_posterior(path: str, domain: Domain) -> Posterior: ...
def load_proxies(path: str, envs: Envs) -> Tuple[FloatArray, str]: ...
def plan_with_mean(env: Environment, posterior: Posterior) -> Plan: ...
def plan_risk_averse(env: Environment, posterior: Posterior, *, samples: int = 32, quantile: float = 0.1) -> Plan: ...
def regret(
    tests: Envs,
    truth: ArrayLike,
    policies: Mapping[str, Union[ArrayLike, Posterior]],
    *,
    threads: int = 0,
    samples: int = 32,
    quantile: float = 0.1,
) -> dict[str, Any]:
    """policies, environments, mean, sd, regret (T, P), planned, reference, status, plan_status."""

def feasible_sets(envs: Envs, tables: Tables, truth: ArrayLike) -> dict[str, Any]: ...
def simulate_designer(
    envs: Envs,
    truth: ArrayLike,
    mode: str = "independent",
    *,
    seed: int = 1,
    threads: int = 0,
    beta: float = 20.0,
    joint_beta: float = 0.0,
    candidates: int = 2000,
) -> FloatArray:
    """(environments, k) for independent design, (k,) for joint, as `ird design`."""

def simulate_slider_designer(
    envs: Envs,
    truth: ArrayLike,
    mode: str = "independent",
    *,
    seed: int = 1,
    perception_noise: float = 0.15,
    choice_temperature: float = 0.1,
    motor_noise: float = 0.1,
    initial_step: float = 0.25,
    step_shrink: float = 0.5,
    sliders_per_run: int = 1,
    max_runs_per_environment: int = 20,
    patience: int = 8,
    point_seconds: float = 1.1,
    button_seconds: float = 0.1,
    mental_seconds: float = 1.35,
    response_seconds: float = 0.1,
) -> dict[str, Any]:
    """The slider-tuning designer: proxies, matched, runs, seconds, events."""

def generate_training_set(
    domain: Domain,
    truth: ArrayLike,
    *,
    seed: int = 1,
    threads: int = 0,
    count: int = 5,
    proxies: int = 2000,
    max_feasible: float = 0.5,
    min_feasible: float = 0.002,
    max_intersection: float = 0.05,
    min_intersection: float = 0.0005,
    allow_alike: bool = False,
    allow_all_features: bool = False,
    features_present: int = 0,
    search: str = "sets",
    max_attempts: int = 200,
) -> Tuple[World, dict[str, Any]]: ...
def run_experiment(
    training: World,
    truth: ArrayLike,
    *,
    prior: Optional[Mapping[str, Any]] = None,
    threads: int = 0,
    beta: float = 20.0,
    joint_normaliser: str = "product",
    designers: int = 10,
    designer: Optional[Mapping[str, Any]] = None,
    proxies: int = 10000,
    test_count: int = 100,
    sampler: Optional[Mapping[str, Any]] = None,
    risk_averse: Optional[Mapping[str, Any]] = None,
    seed: int = 1,
) -> dict[str, Any]:
    """The paper's study on one training set (`ird demo`): the ird.experiment_result dict."""

def analyze(path: str, factors: Optional[Sequence[str]] = None) -> dict[str, Any]:
    """A study export's analysis (`ird analyze`): the ird.analysis dict."""

def settings_fields() -> dict[str, list[dict[str, Any]]]: ...
