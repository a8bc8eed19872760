"""Closed-loop evaluation: corrections around a nominal gait, the gust task and the robustness protocol."""
