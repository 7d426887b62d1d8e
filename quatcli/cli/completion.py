import click
from click.shell_completion import get_completion_class

SHELLS = ("bash", "zsh", "fish")


def completion_script(cli: click.Command, shell: str) -> str:
    """The completion script click generates for ``shell``; completions/
    holds these, and a test keeps them in sync."""
    cls = get_completion_class(shell)
    return cls(cli, {}, "quatcli", "_QUATCLI_COMPLETE").source()


@click.command(epilog="""\b
Examples:
  quatcli completion bash > ~/.local/share/bash-completion/completions/quatcli
  quatcli completion zsh > "${fpath[1]}/_quatcli"
  quatcli completion fish > ~/.config/fish/completions/quatcli.fish
""")
@click.argument("shell", type=click.Choice(SHELLS))
@click.pass_context
def completion(ctx, shell):
    """Print the shell completion script for SHELL."""
    click.echo(completion_script(ctx.find_root().command, shell), nl=False)
