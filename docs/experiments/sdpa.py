import numpy as np, subprocess, sys
def read(path):
    toks=[]; lines=open(path).read().split('\n')
    body=[l for l in lines if l.strip() and not l.startswith('"') and not l.startswith('*')]
    body=[l.split('=')[0] if '=' in l else l for l in body]
    it=iter(' '.join(body).replace(',',' ').replace('{',' ').replace('}',' ').replace('(',' ').replace(')',' ').split())
    def nxt(): return next(it)
    m=int(nxt()); nb=int(nxt()); bs=[int(nxt()) for _ in range(nb)]
    c=np.array([float(nxt()) for _ in range(m)])
    G=[[np.zeros((abs(b),abs(b))) for b in bs] for _ in range(m+1)]
    for t in it:
        i=int(t); b=int(nxt())-1; r=int(nxt())-1; cc=int(nxt())-1; v=float(nxt())
        G[i][b][r,cc]=v; G[i][b][cc,r]=v
    return m,bs,c,G
def write(path,bs,c,G):
    m=len(c)
    with open(path,'w') as f:
        f.write(f"{m}\n{len(bs)}\n{' '.join(map(str,bs))}\n{' '.join(repr(float(v)) for v in c)}\n")
        for i in range(m+1):
            for b,Mb in enumerate(G[i]):
                n=Mb.shape[0]
                for r in range(n):
                    for cc in range(r,n):
                        if Mb[r,cc]!=0: f.write(f"{i} {b+1} {r+1} {cc+1} {Mb[r,cc]!r}\n")
def csdp(path):
    out=subprocess.run(['csdp',path,path+'.sol'],capture_output=True,text=True).stdout
    y=np.array([float(v) for v in open(path+'.sol').readline().split()])
    return y,out
