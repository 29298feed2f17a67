"""Figure 1 of the paper from Python: V(AP) and V(P1) against the initial position ξ0, for
a_IC² = 1 and 10, and the gap V(AP) − V(P1) on its own axis.

    pip install ./python matplotlib       # from the repository's root
    python examples/python/figure1.py     # writes fig1.csv and fig1.png here

The grid is the library's default (the CLI's `sweep`), the table the one `diffusion-guidance
sweep` writes. A killed run resumes from fig1.csv. With a Dask scheduler's address as the
first argument, each point runs as a task on that cluster:

    python examples/python/figure1.py tcp://scheduler:8786
"""

import sys

import diffusion_guidance as dg


def main():
    client = None
    if len(sys.argv) > 1:
        from distributed import Client

        client = Client(sys.argv[1])
    table = dg.sweep(client=client, out="fig1.csv")  # the paper's example, the default grid
    print(table.to_string(index=False))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: wrote fig1.csv only")
        return
    fig, (costs, gap) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True,
                                     gridspec_kw={"height_ratios": [2, 1]})
    for aic2, rows in table.groupby("aic2"):
        line, = costs.plot(rows.xi0, rows.v_ap, "o-", label=f"V(AP), $a_{{IC}}^2$ = {aic2:g}")
        costs.plot(rows.xi0, rows.v_p1, "s--", color=line.get_color(),
                   label=f"V(P1), $a_{{IC}}^2$ = {aic2:g}")
        gap.plot(rows.xi0, rows.v_ap - rows.v_p1, "o-", color=line.get_color(),
                 label=f"$a_{{IC}}^2$ = {aic2:g}")
    costs.set_yscale("log")
    costs.set_ylabel("optimal cost")
    costs.legend(fontsize="small")
    gap.set_xlabel("initial position ξ0")
    gap.set_ylabel("V(AP) − V(P1)")
    gap.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig("fig1.png", dpi=120)
    print("wrote fig1.csv and fig1.png")


if __name__ == "__main__":
    main()
