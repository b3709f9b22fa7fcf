"""The ledger of the thesis's claims, each checked against what the presets give.

One record per claim the thesis makes in a caption, table or sentence
(``ledger.toml``): where it stands, the words it rests on, the presets it
needs and a predicate over their ``metrics.json`` (or ``gains.json``) that
names the metrics it reads and computes none. :func:`load_ledger` validates
a ledger before anything runs; :func:`evaluate` judges each claim
(reproduced, not reproduced, not checkable) with a one-line reason linking
to ``docs/thesis-mapping.md``; :func:`claims_document`,
:func:`markdown_report` and :func:`html_report` write the report
``hybridkit reproduce`` produces.

Examples
--------
>>> from analysis.claims import load_ledger
>>> claims = load_ledger()
>>> next(c for c in claims if c.id == "B-3.trapped").presets
('figB-3',)
"""

from analysis.claims._catalogue import KINDS as KINDS
from analysis.claims._catalogue import document_name as document_name
from analysis.claims._documents import MissingMetric as MissingMetric
from analysis.claims._documents import Reference as Reference
from analysis.claims._documents import parse_reference as parse_reference
from analysis.claims._evaluate import ClaimResult as ClaimResult
from analysis.claims._evaluate import PresetFailed as PresetFailed
from analysis.claims._evaluate import evaluate as evaluate
from analysis.claims._evaluate import summary_line as summary_line
from analysis.claims._evaluate import tally as tally
from analysis.claims._ledger import CHAPTERS as CHAPTERS
from analysis.claims._ledger import LEDGER_PATH as LEDGER_PATH
from analysis.claims._ledger import Claim as Claim
from analysis.claims._ledger import LedgerError as LedgerError
from analysis.claims._ledger import load_ledger as load_ledger
from analysis.claims._ledger import parse_ledger as parse_ledger
from analysis.claims._ledger import select as select
from analysis.claims._predicates import Compare as Compare
from analysis.claims._predicates import Count as Count
from analysis.claims._predicates import Holds as Holds
from analysis.claims._predicates import NotCheckable as NotCheckable
from analysis.claims._predicates import Outcome as Outcome
from analysis.claims._predicates import Ratio as Ratio
from analysis.claims._predicates import Status as Status
from analysis.claims._predicates import Value as Value
from analysis.claims._predicates import Verdict as Verdict
from analysis.claims._predicates import predicate_from as predicate_from
from analysis.claims._report import CLAIMS_SCHEMA_VERSION as CLAIMS_SCHEMA_VERSION
from analysis.claims._report import claims_document as claims_document
from analysis.claims._report import compare_documents as compare_documents
from analysis.claims._report import html_report as html_report
from analysis.claims._report import markdown_report as markdown_report

__all__ = [
    "CHAPTERS",
    "CLAIMS_SCHEMA_VERSION",
    "KINDS",
    "LEDGER_PATH",
    "Claim",
    "ClaimResult",
    "Compare",
    "Count",
    "Holds",
    "LedgerError",
    "MissingMetric",
    "NotCheckable",
    "Outcome",
    "PresetFailed",
    "Ratio",
    "Reference",
    "Status",
    "Value",
    "Verdict",
    "claims_document",
    "compare_documents",
    "document_name",
    "evaluate",
    "html_report",
    "load_ledger",
    "markdown_report",
    "parse_ledger",
    "parse_reference",
    "select",
    "summary_line",
    "tally",
]
