"""Closed-loop evaluation: the robustness protocol (:mod:`.robustness`) that flies disturbed
episodes of any controller on the gust task (:mod:`flapgym.envs.gust`). See docs/closed_loop.md.
"""
