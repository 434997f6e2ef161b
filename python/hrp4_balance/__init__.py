"""CoM balance regions of multi-contact stances (the hrp4_balance C++ library, via pybind11).

    import hrp4_balance
    region = hrp4_balance.compute_region("stance.json")          # or a dict, or stabiliplus XML
    region.status, region.vertices, region.halfspaces, region.faces, region.stats
    region.margin([0.0, 0.0, 0.8]), region.chebyshev_center()
"""
from ._hrp4_balance import Region, __version__, chebyshev_center, compute_region, margin

__all__ = ["Region", "__version__", "chebyshev_center", "compute_region", "margin"]
