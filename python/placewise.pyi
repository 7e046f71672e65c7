# Type stub of the compiled module `placewise` (python/module.cc).
from typing import Any, Optional, Sequence, Union, overload

import numpy

class InputError(ValueError):
    """Bad input: a malformed scene, an unknown object, a bad option."""
    message: str
    field: str  # where: "objects[2].position", "arm", ""

class Scene:
    """A table and the objects on it (docs/scene-format.md)."""
    @staticmethod
    def load(path: str) -> "Scene": ...
    @staticmethod
    def from_json(text: str) -> "Scene": ...
    @staticmethod
    def from_dict(scene: dict) -> "Scene": ...
    def to_json(self) -> str: ...
    def to_dict(self) -> dict: ...
    def save(self, path: str) -> None: ...
    @property
    def ids(self) -> list[str]: ...
    @property
    def table_size(self) -> list[float]: ...
    @property
    def held(self) -> Optional[str]: ...
    def position(self, id: str) -> numpy.ndarray: ...

class PlaceResult:
    status: str  # "ok" | "infeasible" | "refused" (off the table: "on the floor")
    ok: bool
    message: str
    object: str
    position: numpy.ndarray  # table frame, metres
    yaw: float  # radians
    checks: list[dict]  # description, holds, margin, gap
    blocking: list[int]
    scene: Optional[Scene]
    solve_ms: float
    def __bool__(self) -> bool: ...

class PlanResult:
    status: str  # "ok" | "refused" | "needs_clarification" | "step_limit" | "model_failed"
    ok: bool
    final_answer: str
    message: str
    reason: str
    question: str
    candidates: list[str]
    scene: Scene
    steps: list[dict]  # thought, action, action_input, observation, ok
    def __bool__(self) -> bool: ...

def place(scene: Scene, object: str, where: Optional[str] = None,
          constraints: Union[None, str, dict, list] = None) -> PlaceResult: ...
@overload
def plan(scene: Scene, command: str, llm: str = "offline", arm: str = "none",  # "panda", "fixed"
         max_steps: int = 0,
         placer_llm: str = "", llm_url: str = "", timeout: float = 120.0) -> PlanResult: ...
@overload
def plan(scene: Scene, command: Sequence[str], llm: str = "offline", arm: str = "none",
         max_steps: int = 0, placer_llm: str = "", llm_url: str = "",
         timeout: float = 120.0) -> list[PlanResult]: ...
def holds(scene: Scene, constraint: Union[str, dict], where: Optional[str] = None) -> bool: ...
def check(scene: Scene, goals: list, start: Optional[Scene] = None) -> dict: ...
def evaluate(suite: str, llm: str = "offline", arm: str = "none", repeat: int = 1, jobs: int = 1,
             out_dir: str = "") -> dict[str, Any]: ...
def render(scene: Scene, path: str, title: str = "") -> None: ...
