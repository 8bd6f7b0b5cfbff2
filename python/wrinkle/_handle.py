"""Base class of the Python wrappers of opaque C handles (wr_grid, wr_gl,
wr_relax, wr_analysis, ...): ``close()`` destroys the C object (idempotent),
``with`` closes on exit, and garbage collection closes as a last resort.

A handle that others depend on (a grid under GL functionals, which keep a
pointer to it in C) is kept alive by them: the dependent references it in
``_keep`` and registers with ``_attach``; ``close()`` on the grid while a
dependent is open only marks it, and the C object is destroyed when the
last dependent closes (so no C object ever sees a freed grid)."""
import ctypes
import weakref


class ClosedError(ValueError):
    """Operation on a closed libwrinkle object."""


class Handle:
    _destroy_fn = None  # staticmethod(lambda ptr: lib.wr_x_destroy(ptr))

    def __init__(self):
        self._h = None
        self._keep = []
        self._users = weakref.WeakSet()
        self._close_pending = False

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
        """Destroy the C object (safe to call twice); deferred while
        dependent handles are open."""
        users = getattr(self, "_users", None)
        if users is not None and any(not u.closed for u in list(users)):
            self._close_pending = True
            return
        h = getattr(self, "_h", None)
        if h is not None and h.value:
            self._h = None
            type(self)._destroy_fn(h)
        keep, self._keep = getattr(self, "_keep", []), []
        for k in keep:
            if isinstance(k, Handle):
                k._detach(self)

    def _attach(self, user):
        """Register a handle that uses this one's C object."""
        self._users.add(user)

    def _detach(self, user):
        self._users.discard(user)
        if self._close_pending:
            self.close()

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
