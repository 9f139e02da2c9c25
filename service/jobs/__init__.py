"""Jobs: what a request is (identity), where its route is (introspection), the app a job loads, its progress, the
in-process call of a path, and how a job runs (execution). The names other modules use, from one place."""

from service.jobs.app_loading import load_app
from service.jobs.execution import execute_job, inside_job, running_job
from service.jobs.identity import answer_key, answer_version, canonical_request, is_model_path, request_key
from service.jobs.in_process import Answer, answer_in_process, post_in_process
from service.jobs.introspection import JOBS_PATH, PostRoutes, body_model, find_post_route, validation_errors
from service.jobs.progress_writer import ProgressWriter, time_limit_message

__all__ = [
    "JOBS_PATH",
    "Answer",
    "PostRoutes",
    "ProgressWriter",
    "answer_in_process",
    "answer_key",
    "answer_version",
    "body_model",
    "canonical_request",
    "execute_job",
    "find_post_route",
    "inside_job",
    "is_model_path",
    "load_app",
    "post_in_process",
    "request_key",
    "running_job",
    "time_limit_message",
    "validation_errors",
]
