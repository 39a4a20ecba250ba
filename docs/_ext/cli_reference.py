"""The command-line reference, rendered from ``build_parser()`` at build time.

``.. halfcar-cli-reference::`` walks :func:`lti.app.cli.parser.build_parser` and writes one
section per command (``halfcar check`` ...): its one-line help, its usage, its description
and epilog, and every option with its metavar, choices and help, the defaults expanded by
the parser's own help formatter (so the page says what ``halfcar COMMAND --help`` says).
The reference cannot drift from the code: there is no other copy of it.

Why not sphinx-argparse: it parses every help string as reStructuredText, while ours are
plain text written for a terminal (``*``, ``|``, ``[vehicle]`` and backquotes in them
render wrongly or fail the build), and it shows defaults the terminal help deliberately
leaves out (``Default: False`` for every flag, ``Default: None``).  This renders the text
as the terminal shows it.

Each command's section has the label ``cli-COMMAND`` (``:ref:`cli-check```).
"""

from __future__ import annotations

import argparse
import importlib

from docutils import nodes
from docutils.parsers.rst import Directive, directives

__all__ = ["command_parsers", "setup"]

#: Width of the usage lines.
WIDTH = 72


def command_parsers(parser: argparse.ArgumentParser):
    """``(subparsers action, {command: (one-line help, parser)})`` of the top parser."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    helps = {a.dest: a.help for a in sub._choices_actions}
    return sub, {name: (helps.get(name, ""), p) for name, p in sub.choices.items()}


def _formatter(parser):
    fmt = parser.formatter_class(prog=parser.prog, width=WIDTH)
    return fmt


def _usage(parser) -> str:
    fmt = _formatter(parser)
    fmt.add_usage(parser.usage, parser._actions, parser._mutually_exclusive_groups, prefix="")
    return fmt.format_help().strip()


def _text(text: str) -> nodes.paragraph:
    return nodes.paragraph(text, text)


def _options(parser) -> nodes.definition_list:
    fmt = _formatter(parser)
    dl = nodes.definition_list(classes=["cli-options"])
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) or action.help == argparse.SUPPRESS:
            continue
        invocation = fmt._format_action_invocation(action)
        help_text = fmt._expand_help(action) if action.help else ""
        if action.required:
            help_text = f"(required) {help_text}"
        item = nodes.definition_list_item()
        term = nodes.term()
        term += nodes.literal(invocation, invocation)
        definition = nodes.definition()
        definition += _text(help_text)
        item += [term, definition]
        dl += item
    return dl


def _section(directive, name: str, title: str, body: list[nodes.Node]) -> nodes.section:
    label = f"cli-{name}"
    section = nodes.section(ids=[label], names=[label])
    section += nodes.title(title, title)
    section += body
    directive.state.document.note_explicit_target(section)
    return section


class CliReference(Directive):
    """``.. halfcar-cli-reference::`` (options ``:module:`` and ``:func:``)."""

    has_content = False
    option_spec = {"module": directives.unchanged, "func": directives.unchanged}

    def run(self):
        module = importlib.import_module(self.options.get("module", "lti.app.cli.parser"))
        parser = getattr(module, self.options.get("func", "build_parser"))()
        sub, commands = command_parsers(parser)
        out: list[nodes.Node] = []
        top = [_text(parser.description or ""),
               nodes.literal_block(_usage(parser), _usage(parser), language="text"),
               _options(parser)]
        table = nodes.definition_list(classes=["cli-commands"])
        for name, (help_text, _) in commands.items():
            item = nodes.definition_list_item()
            term = nodes.term()
            ref = nodes.reference("", "", internal=True, refid=f"cli-{name}")
            ref += nodes.literal(name, name)
            term += ref
            definition = nodes.definition()
            definition += _text(help_text or "")
            item += [term, definition]
            table += item
        top += [nodes.rubric("Commands", "Commands"), table]
        out.append(_section(self, "halfcar", "halfcar", top))
        for name, (help_text, p) in commands.items():
            body: list[nodes.Node] = [_text(help_text or "")]
            usage = _usage(p)
            body.append(nodes.literal_block(usage, usage, language="text"))
            if p.description and p.description.rstrip(".").lower() != (help_text or "").lower():
                body.append(_text(p.description))
            body.append(_options(p))
            if p.epilog:
                body.append(_text(p.epilog))
            out.append(_section(self, name, f"halfcar {name}", body))
        return out


def setup(app):
    app.add_directive("halfcar-cli-reference", CliReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
