"""Python policies: what run() accepts as one, and how it becomes a factory the library calls."""

import inspect


class Policy:
    """An optional base class of Python policies: every hook but choose() does nothing.

    A policy class is built once per run with the run's PolicyContext (problem, alpha, gamma, options, rng)
    if its constructor takes an argument. The simulation calls, in the UAV's actor:
      begin_episode(context)   before each episode (an EpisodeContext: episode, epsilon, learning)
      choose(state) -> node    the next node, 0-based, among state.waiting()
      observe(transition)      after every step (a Transition: state, action, revenue, next_state, served)
      learn(transition)        after every step of a training episode, if `learns` is true
      end_episode()            after each episode
      info() -> dict           once, after the run: summary.json's policy_info (values as text)
    A learner sets `learns = True` to get the scenario's training episodes ([training] episodes) before
    its evaluation round. A class attribute `options = {"key": "default"}` (or {"key": ("default",
    "help")}) declares options: scenario keys of the policy's own section, [name] key = value, given to the
    policy as text. {"key": {"default": "0.5", "help": "...", "kind": "real", "min": 0, "max": 1}} declares
    a typed one (kind real, integer, choice with "choices": [...], or text), checked when the scenario is
    read and given to the policy as a float, an int or a str.
    """

    learns = False
    options = {}

    def __init__(self, context=None):
        self.context = context

    def begin_episode(self, context):
        pass

    def choose(self, state):
        raise NotImplementedError("a policy's choose(state) returns the next node")

    def observe(self, transition):
        pass

    def learn(self, transition):
        pass

    def end_episode(self):
        pass

    def info(self):
        return {}


class _FunctionPolicy:
    """A function choose(state, problem) as a policy."""

    def __init__(self, function, problem):
        self.function, self.problem = function, problem

    def choose(self, state):
        return self.function(state, self.problem)


def _summary(value):
    doc = inspect.getdoc(value)
    line = doc.strip().splitlines()[0] if doc else ""
    return line or f"Python policy {getattr(value, '__qualname__', type(value).__name__)}"


_KINDS = ("text", "real", "integer", "choice")


def _options(cls):
    """The options as (key, default, help, kind, min, max, choices): the reader checks every value as its
    kind says, whether or not the run uses the policy."""
    out = []
    for key, spec in dict(getattr(cls, "options", {}) or {}).items():
        if isinstance(spec, dict):
            unknown = set(spec) - {"default", "help", "kind", "min", "max", "choices"}
            if unknown or "default" not in spec:
                raise TypeError(f"options: '{key}' is a dict of default, help, kind, min, max, choices "
                                f"(default required){': not ' + ', '.join(sorted(unknown)) if unknown else ''}")
            kind = spec.get("kind", "text")
            if kind not in _KINDS:
                raise TypeError(f"options: '{key}' has kind '{kind}': one of {', '.join(_KINDS)}")
            bound = (lambda v: None if v is None else float(v)) if kind == "real" else \
                (lambda v: None if v is None else int(v))
            out.append((str(key), str(spec["default"]), str(spec.get("help", "an option of a Python policy")), kind,
                        bound(spec.get("min")), bound(spec.get("max")), [str(c) for c in spec.get("choices", [])]))
            continue
        default, help_text = spec if isinstance(spec, tuple) else (spec, "an option of a Python policy")
        out.append((str(key), str(default), str(help_text), "text", None, None, []))
    return out


def _takes_context(cls):
    try:
        parameters = list(inspect.signature(cls).parameters.values())
    except (TypeError, ValueError):
        return True
    return any(p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD, p.VAR_POSITIONAL) for p in parameters)


def policy_specs(policies):
    """The Python policies of a run()'s `policies` dict as (name, summary, options, factory), the
    factory called with the PolicyContext; registered names (value None) are left to the library."""
    specs = []
    for name, value in policies.items():
        if not isinstance(name, str):
            raise TypeError(f"policies: a policy's name is a str, not {type(name).__name__}")
        if value is None:
            continue
        if isinstance(value, type):
            cls = value
            factory = cls if _takes_context(cls) else (lambda context, cls=cls: cls())
            specs.append((name, _summary(cls), _options(cls), factory))
        elif hasattr(value, "choose"):
            specs.append((name, _summary(type(value)), _options(type(value)), lambda context, obj=value: obj))
        elif callable(value):
            specs.append((name, _summary(value), [],
                          lambda context, f=value: _FunctionPolicy(f, context.problem)))
        else:
            raise TypeError(f"policies: '{name}' is a {type(value).__name__}: give None (a registered policy), "
                            "a function choose(state, problem), a policy class or an object with choose(state)")
    return specs
