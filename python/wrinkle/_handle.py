"""Base class of the Python wrappers of opaque C handles (wr_grid, wr_gl,
wr_relax, wr_analysis, ...): ``close()`` destroys the C object (idempotent),
``with`` closes on exit, and garbage collection closes as a last resort.
Objects that a handle depends on (a grid under a functional) are kept
referenced in ``_keep`` so that they outlive it."""
import ctypes


class ClosedError(ValueError):
    """Operation on a closed libwrinkle object."""


class Handle:
    _destroy_fn = None  # staticmethod(lambda ptr: lib.wr_x_destroy(ptr))

    def __init__(self):
        self._h = None
        self._keep = []

    def _set_handle(self, h):
        self._h = h if isinstance(h, ctypes.c_void_p) else ctypes.c_void_p(h)

    def _ptr(self):
        h = getattr(self, "_h", None)
        if h is None or not h.value:
            raise ClosedError("%s is closed" % type(self).__name__)
        return h

    @property
    def closed(self):
        h = getattr(self, "_h", None)
        return h is None or not h.value

    def close(self):
        """Destroy the C object now (safe to call twice)."""
        h = getattr(self, "_h", None)
        if h is not None and h.value:
            self._h = None
            type(self)._destroy_fn(h)
        self._keep = []

    def __enter__(self):
        self._ptr()
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass
