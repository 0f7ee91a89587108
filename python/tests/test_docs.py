"""Every Python-visible class and function has a docstring (for help())."""

import inspect

import contact2d as c2d


def test_every_public_name_has_a_docstring():
    missing = []
    for module in [c2d, c2d.paper]:
        for name in module.__all__:
            item = getattr(module, name)
            if inspect.isclass(item) or callable(item):
                if not (item.__doc__ or "").strip():
                    missing.append(f"{module.__name__}.{name}")
            if inspect.isclass(item):
                for attribute, member in vars(item).items():
                    if attribute.startswith("_"):
                        continue
                    if not (getattr(member, "__doc__", None) or "").strip():
                        missing.append(f"{name}.{attribute}")
    assert not missing, missing


def test_the_module_docstring_runs():
    """The first model of the package's docstring."""
    namespace = {}
    code = c2d.__doc__.split("::", 1)[1].split("The Rust documentation")[0]
    exec(inspect.cleandoc(code), namespace)
    assert namespace["simulation"].step_count == 40
